#!/usr/bin/env python3
"""The multiple-scattering methods against the full reference, by sun zenith (docs/accuracy.md
"Iterated orders"): tables baked with `--multiple-scattering approx` and `orders` (and `none`),
sampled by `skylut eval --lut`, against single scattering plus the Monte Carlo multiple
scattering (`skylut eval --multiple --paths 32768 --seed 1`).

Geometries: camera altitudes 0, 5 and 20 km, sun zeniths 0, 45, 75, 85, 90, 95 deg, view
zeniths 0, 45, 80, 88, 100, 140 deg, azimuths 0 and 180 deg, less the ground views from 0 m.
Error: the largest relative error over the channels; from 85 deg on relative to
max(reference, 1e-4 x the noon zenith radiance). Writes docs/bench/multiple_scattering_methods.json
and prints the markdown tables: each method against the reference by sun zenith, and the
approximation against the orders by sun zenith and altitude.

usage: scripts/multiple_scattering_table.py [--skylut build/bin/skylut] [--work DIR] [--from-json FILE]
                                            [--reference-from FILE]

--reference-from FILE takes the Monte Carlo reference of each geometry from a saved run (the
same geometries, paths and seed give the same values) and samples only the tables.
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import subprocess
import tempfile

SUNS = [0, 45, 75, 85, 90, 95]
VIEWS = [0, 45, 80, 88, 100, 140]
ALTITUDES = [0, 5000, 20000]
METHODS = ["approx", "orders", "none"]


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def geometry_args(h, v, s, a):
    return ["--altitude", str(h), "--view-zenith", str(v), "--sun-zenith", str(s), "--azimuth", str(a)]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--skylut", default="build/bin/skylut")
    p.add_argument("--work", default=None, help="directory for the baked tables (default: a temporary one)")
    p.add_argument("--out", default="docs/bench/multiple_scattering_methods.json")
    p.add_argument("--from-json", default=None, help="print the tables of a saved run instead of measuring")
    p.add_argument("--reference-from", default=None,
                   help="reuse the Monte Carlo reference of a saved run (same geometries), sample only the tables")
    args = p.parse_args()
    if args.from_json:
        with open(args.from_json) as f:
            print_tables(json.load(f))
        return
    work = args.work or tempfile.mkdtemp(prefix="skylut_ms_")
    for m in METHODS:
        d = os.path.join(work, m)
        if not os.path.exists(os.path.join(d, "skylut.json")):
            run([args.skylut, "bake", "--preset", "earth", "--multiple-scattering", m, "--verify", "0", "--out", d, "-q"])
    keys = ["altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg"]
    saved = None
    if args.reference_from:
        with open(args.reference_from) as f:
            saved = json.load(f)
        noon = saved["noon_zenith_total"]
        saved = {tuple(r["geometry"][k] for k in keys): r for r in saved["rows"]}
    else:
        noon = json.loads(run([args.skylut, "eval", "--preset", "earth", *geometry_args(0, 0, 0, 0), "--multiple",
                               "--paths", "32768", "--seed", "1"]))["total_radiance"]
    cases = [(h, v, s, a) for h in ALTITUDES for s in SUNS for v in VIEWS for a in (0, 180) if not (h == 0 and v > 90)]

    def evaluate(g):
        if saved is not None:
            full = saved[tuple(g)]
            reference = {"reference_total": full["reference_total"], "reference_3sigma": full["reference_3sigma"]}
        else:
            full = json.loads(run([args.skylut, "eval", "--preset", "earth", *geometry_args(*g), "--multiple", "--paths",
                                   "32768", "--seed", "1"]))
            reference = {"reference_total": full["total_radiance"],
                         "reference_3sigma": [3 * e for e in full["multiple_standard_error"]]}
        row = {"geometry": dict(zip(keys, g)), **reference}
        for m in METHODS:
            lut = json.loads(run([args.skylut, "eval", "--preset", "earth", *geometry_args(*g), "--lut", os.path.join(work, m)]))
            row[m] = lut.get("lut_total_radiance", lut["lut_radiance"])
        return row

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        rows = list(pool.map(evaluate, cases))

    data = {"noon_zenith_total": noon, "rows": rows}
    with open(args.out, "w") as f:
        json.dump(data, f, indent=1)
    print_tables(data)


def print_tables(data):
    noon, rows = data["noon_zenith_total"], data["rows"]

    def error(row, values, ref_values):
        s = row["geometry"]["sun_zenith_deg"]
        out = 0.0
        for c in range(3):
            ref = ref_values[c]
            den = max(ref, 1e-4 * noon[c]) if s >= 85 else ref
            out = max(out, abs(values[c] - ref) / den)
        return out

    def cell(e):
        return "%.3g %% / %.3g %%" % (100 * statistics.median(e), 100 * max(e))

    print("| sun zenith | geometries | orders: median / max | approx: median / max | single scattering alone: median / max | reference's 3σ: median / max |")
    print("|---|---|---|---|---|---|")
    for s in SUNS:
        sel = [r for r in rows if r["geometry"]["sun_zenith_deg"] == s]
        cols = [cell([error(r, r[m], r["reference_total"]) for r in sel]) for m in ("orders", "approx", "none")]
        cols.append(cell([max(r["reference_3sigma"][c] / r["reference_total"][c] for c in range(3)) for r in sel]))
        print("| %d° | %d | %s |" % (s, len(sel), " | ".join(cols)))
    print()
    print("The approximation against the orders (no Monte Carlo noise), median / p90 / max:")
    print()
    print("| sun zenith | " + " | ".join("%d km" % (h // 1000) for h in ALTITUDES) + " |")
    print("|---|" + "---|" * len(ALTITUDES))
    for s in SUNS:
        cols = []
        for h in ALTITUDES:
            e = sorted(error(r, r["approx"], r["orders"]) for r in rows
                       if r["geometry"]["sun_zenith_deg"] == s and r["geometry"]["altitude_m"] == h)
            p90 = e[min(len(e) - 1, int(0.9 * len(e)))]
            cols.append("%.3g %% / %.3g %% / %.3g %%" % (100 * statistics.median(e), 100 * p90, 100 * e[-1]))
        print("| %d° | %s |" % (s, " | ".join(cols)))


if __name__ == "__main__":
    main()
