#!/usr/bin/env python3
"""Flattens skylut sources with #include into one file: the GLSL runtime, one file per dialect
(no #include, no #line), and the generator's OpenCL program (shared math included).

    flatten_glsl.py --entry runtime_glsl/skylut.glsl --include-dir runtime_glsl \
        --include-dir shared_math --dialect 330 --version 0.1.0 --out skylut_glsl330.glsl
    flatten_glsl.py --entry generator/kernels/bake.cl --include-dir generator/kernels \
        --include-dir shared_math --dialect opencl --version 0.1.0 --out skylut_kernels.cl

`#include "x"` lines are replaced by the file's text, resolved relative to the including
file first, then against each --include-dir in order; every file is inlined once (the
include guards would drop repeats anyway). Plain OpenGL compilers reject `#line N "file"`
(GLSL's #line takes a source-string number, not a name) and have no include support, which is
why engines get this form. OpenCL C has the C preprocessor's `#line N "file"`: the OpenCL
output carries one at the start of every file and after every include, so a kernel build log
names the original file and line.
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
    "opencl": "OpenCL C 1.2",
}


def resolve(name, including_dir, include_dirs):
    for base in [including_dir, *include_dirs]:
        candidate = (base / name).resolve()
        if candidate.is_file():
            return candidate
    return None


def display_name(path, include_dirs):
    """The file's name relative to the include directory holding it (as an #include names it)."""
    for base in include_dirs:
        if path.is_relative_to(base):
            return path.relative_to(base).as_posix()
    return path.name


def inline(path, include_dirs, seen, out, chain, line_directives):
    if path in seen:
        return
    seen.add(path)
    name = display_name(path, include_dirs)
    if line_directives:
        out.append(f'#line 1 "{name}"')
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
        inline(target, include_dirs, seen, out, chain + [path], line_directives)
        if line_directives:
            out.append(f'#line {number + 1} "{name}"')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--entry", required=True, type=pathlib.Path)
    ap.add_argument("--include-dir", action="append", default=[], type=pathlib.Path)
    ap.add_argument("--dialect", required=True, choices=sorted(DIALECTS))
    ap.add_argument("--version", required=True, help="skylut version stamped in the header")
    ap.add_argument("--out", required=True, type=pathlib.Path)
    args = ap.parse_args()
    body = []
    opencl = args.dialect == "opencl"
    inline(args.entry.resolve(), [d.resolve() for d in args.include_dir], set(), body, [], opencl)
    if opencl:
        header = [
            f"// skylut {args.version} table generator: the {DIALECTS[args.dialect]} program, flattened.",
            f"// Generated at build time from {args.entry.name} and shared_math/ (do not edit).",
        ]
    else:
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
