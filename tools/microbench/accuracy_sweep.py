#!/usr/bin/env python3
"""Size/error trade-off of the baked tables: bakes each configuration with `skylut bake`,
measures it with `skylut accuracy --json` over the fixed geometry set, and prints a Markdown
table (the one in docs/accuracy.md). Standard library only.

    python3 tools/microbench/accuracy_sweep.py [--skylut build/bin/skylut] [--count 10000]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

# (label, extra bake flags)
CONFIGS = [
    ("T 512x128, S 32x128x32x8 (Bruneton's sizes)", ["--size-scattering", "32x128x32x8"]),
    ("T 256x64, S 32x64x64x8", ["--size-transmittance", "256x64"]),
    ("T 512x128, S 32x64x64x8", ["--size-scattering", "32x64x64x8"]),
    ("T 1024x256, S 32x64x64x8", ["--size-transmittance", "1024x256"]),
    ("T 512x128, S 32x64x64x8 half", ["--half"]),
    ("T 512x128, S 32x128x64x8 half", ["--size-scattering", "32x128x64x8", "--half"]),
    ("T 512x128, S 32x64x128x8 half", ["--size-scattering", "32x64x128x8", "--half"]),
    ("T 512x128, S 64x64x64x8 half", ["--size-scattering", "64x64x64x8", "--half"]),
    ("T 512x128, S 32x80x64x8", ["--size-scattering", "32x80x64x8"]),
    ("T 512x128, S 32x80x40x13", ["--size-scattering", "32x80x40x13"]),
    ("T 512x128, S 40x112x40x10 (default)", []),
    ("T 512x128, S 32x64x64x16 half", ["--size-scattering", "32x64x64x16", "--half"]),
    ("T 512x128, S 24x128x48x8", ["--size-scattering", "24x128x48x8"]),
    ("default, 16 samples", ["--samples", "16"]),
    ("default, 32 samples", ["--samples", "32"]),
    ("default, 64 samples", ["--samples", "64"]),
]


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--skylut", default="build/bin/skylut")
    ap.add_argument("--count", type=int, default=10000)
    ap.add_argument("--preset", default="earth")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, flags in CONFIGS:
            out = os.path.join(tmp, "lut")
            print(f"sweep: {label}", file=sys.stderr)
            bake = json.loads(run([args.skylut, "bake", "--preset", args.preset, "--out", out,
                                   "--json", "-q"] + flags))
            acc = json.loads(run([args.skylut, "accuracy", "--lut", out, "--count",
                                  str(args.count), "--json", "-q"]))
            size = sum(os.path.getsize(os.path.join(out, f))
                       for f in ("transmittance.exr", "scattering_rayleigh.exr", "scattering_mie.exr")
                       if os.path.exists(os.path.join(out, f)))
            rows.append((label, size, bake, acc))
    print("| configuration | file MiB | kernel s | T median | T p99 | T max | "
          "L day median | L day p99 | L all p99 (floor) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, size, bake, acc in rows:
        t = acc["transmittance"]
        d = acc["radiance_sun_above_horizon"]
        a = acc["radiance_all_suns_floor_1e-4_noon"]
        print(f"| {label} | {size / 2**20:.1f} | {bake['bake_kernel_s']:.2f} | "
              f"{t['median']:.1e} | {t['p99']:.1e} | {t['max']:.1e} | "
              f"{d['median']:.2%} | {d['p99']:.2%} | {a['p99']:.1%} |")


if __name__ == "__main__":
    main()
