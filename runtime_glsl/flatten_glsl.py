#!/usr/bin/env python3
"""Flattens the skylut GLSL runtime into one file per dialect (no #include, no #line).

    flatten_glsl.py --entry runtime_glsl/skylut.glsl --include-dir runtime_glsl \
        --include-dir shared_math --dialect 330 --version 0.1.0 --out skylut_glsl330.glsl

`#include "x"` lines are replaced by the file's text, resolved relative to the including
file first, then against each --include-dir in order; every file is inlined once (the
include guards would drop repeats anyway). Plain OpenGL compilers reject `#line N "file"`
and have no include support, which is why engines get this form (field notes section 4).
"""
import argparse
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$')
DIALECTS = {
    "330": "#version 330 core",
    "300es": "#version 300 es",
    "450": "#version 450",
}


def resolve(name, including_dir, include_dirs):
    for base in [including_dir, *include_dirs]:
        candidate = (base / name).resolve()
        if candidate.is_file():
            return candidate
    return None


def inline(path, include_dirs, seen, out, chain):
    if path in seen:
        return
    seen.add(path)
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        m = INCLUDE.match(line)
        if not m:
            out.append(line)
            continue
        target = resolve(m.group(1), path.parent, include_dirs)
        if target is None:
            sys.exit(f"flatten_glsl: {path}:{number}: cannot find include \"{m.group(1)}\" "
                     f"(searched {path.parent} and {', '.join(map(str, include_dirs))})")
        out.append(f"// ---- {m.group(1)} " + "-" * max(0, 80 - 9 - len(m.group(1))))
        inline(target, include_dirs, seen, out, chain + [path])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--entry", required=True, type=pathlib.Path)
    ap.add_argument("--include-dir", action="append", default=[], type=pathlib.Path)
    ap.add_argument("--dialect", required=True, choices=sorted(DIALECTS))
    ap.add_argument("--version", required=True, help="skylut version stamped in the header")
    ap.add_argument("--out", required=True, type=pathlib.Path)
    args = ap.parse_args()
    body = []
    inline(args.entry.resolve(), [d.resolve() for d in args.include_dir], set(), body, [])
    header = [
        f"// skylut {args.version} GLSL runtime, flattened for `{DIALECTS[args.dialect]}`.",
        "// Generated at build time from runtime_glsl/ and shared_math/ (do not edit): paste or",
        "// concatenate it right after your #version line. API: docs/glsl_api.md.",
        "",
    ]
    text = "\n".join(header + body) + "\n"
    tmp = args.out.with_suffix(args.out.suffix + ".tmp")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(args.out)  # atomic: a failed run never leaves half a file


if __name__ == "__main__":
    main()
