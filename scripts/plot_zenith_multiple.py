#!/usr/bin/env python3
"""Zenith sky radiance against the sun's zenith angle, 60-108 deg, from the ground, `earth`
preset: single scattering (the reference), the default single-scattering tables, the tables
baked with Hillaire 2020's multiple-scattering approximation (`--multiple-scattering
approx`) and with iterated orders (`--multiple-scattering orders`), and the full sky from the
Monte Carlo reference (`skylut eval --multiple`, with its standard error). Writes the data
(JSON) and the plot (SVG, matplotlib) quoted by docs/accuracy.md "Multiple scattering".

Run from the repository root after a build: python3 scripts/plot_zenith_multiple.py
(needs matplotlib from PyPI; SKYLUT=path/to/skylut overrides build/bin/skylut). Takes about
ten minutes on two CPU cores, nearly all of it the Monte Carlo reference; --reference-from FILE
reuses the reference of a saved run (the same sun zeniths) and samples only the tables.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

SUN_ZENITHS_DEG = list(range(60, 110, 2))  # 60, 62, ..., 108
CHANNELS = ("680 nm", "550 nm", "440 nm")  # the presets' R, G, B (docs/atmosphere_format.md)


def run(cmd):
    done = subprocess.run(cmd, check=True, capture_output=True, text=True)
    return done.stdout


def evaluate(skylut, luts, sun_zenith_deg, target_error, max_paths, saved):
    """One sun zenith: the Monte Carlo reference (or a saved one) and the tables' values at the zenith."""
    geometry = ["--altitude", "0", "--view-zenith", "0", "--sun-zenith", str(sun_zenith_deg), "--azimuth", "0"]
    tables = {name: json.loads(run([skylut, "eval", "--lut", d, *geometry])) for name, d in luts.items()}
    if saved is None:
        full = json.loads(run([skylut, "eval", "--preset", "earth", *geometry, "--multiple", "--target-error",
                               str(target_error), "--max-paths", str(max_paths)]))
        reference = {"single_reference": full["radiance"], "full_reference": full["total_radiance"],
                     "full_standard_error": full["multiple_standard_error"], "multiple_paths": full["multiple_paths"]}
    else:
        reference = {k: saved[k] for k in ("single_reference", "full_reference", "full_standard_error", "multiple_paths")}
    print(f"plot_zenith_multiple: sun zenith {sun_zenith_deg} deg, {reference['multiple_paths']} paths", file=sys.stderr)
    return {
        "sun_zenith_deg": sun_zenith_deg,
        "single_reference": reference["single_reference"],
        "single_tables": tables["single"]["lut_radiance"],
        "approx_tables": tables["approx"]["lut_total_radiance"],
        "orders_tables": tables["orders"]["lut_total_radiance"],
        "full_reference": reference["full_reference"],
        "full_standard_error": reference["full_standard_error"],
        "multiple_paths": reference["multiple_paths"],
    }


def plot(rows, svg_path):
    import matplotlib
    matplotlib.use("svg")
    import matplotlib.pyplot as plt

    z = [r["sun_zenith_deg"] for r in rows]
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for c, name in enumerate(CHANNELS):
        top, bottom = axes[0][c], axes[1][c]
        full = [r["full_reference"][c] for r in rows]
        err = [r["full_standard_error"][c] for r in rows]
        top.errorbar(z, full, yerr=err, fmt="o-", ms=3, color="black", label="full sky (Monte Carlo reference)")
        top.plot(z, [r["approx_tables"][c] for r in rows], "s-", ms=3, color="tab:red",
                 label="tables, approx (Hillaire 2020)")
        top.plot(z, [r["orders_tables"][c] for r in rows], "^-", ms=3, color="tab:green",
                 label="tables, orders (Bruneton 2017)")
        top.plot(z, [r["single_reference"][c] for r in rows], "-", color="tab:blue", label="single scattering (reference)")
        top.plot(z, [r["single_tables"][c] for r in rows], "x", ms=4, color="tab:blue", label="tables, single scattering")
        top.set_yscale("log")
        top.set_title(f"zenith radiance, {name}")
        top.grid(True, which="both", alpha=0.3)
        bottom.plot(z, [100.0 * (r["approx_tables"][c] / r["full_reference"][c] - 1.0) for r in rows], "s-", ms=3,
                    color="tab:red", label="approx")
        bottom.plot(z, [100.0 * (r["orders_tables"][c] / r["full_reference"][c] - 1.0) for r in rows], "^-", ms=3,
                    color="tab:green", label="orders")
        bottom.plot(z, [100.0 * (r["single_reference"][c] / r["full_reference"][c] - 1.0) for r in rows], "-",
                    color="tab:blue", label="single only")
        bottom.axhline(0.0, color="black", lw=0.8)
        bottom.set_ylabel("% against the full sky")
        bottom.set_xlabel("sun zenith angle (deg)")
        bottom.axvline(90.0, color="grey", lw=0.8, ls=":")
        top.axvline(90.0, color="grey", lw=0.8, ls=":")
        bottom.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("radiance per unit solar irradiance (1/sr)")
    axes[0][0].legend(fontsize=7, loc="lower left")
    axes[1][0].legend(fontsize=7, loc="lower left")
    fig.suptitle("earth preset, camera on the ground looking at the zenith")
    fig.tight_layout()
    fig.savefig(svg_path)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", default="docs/bench/zenith_multiple_scattering.json")
    p.add_argument("--svg", default="docs/img/zenith_multiple_scattering.svg")
    p.add_argument("--target-error", type=float, default=0.03, help="Monte Carlo standard error of `multiple`")
    p.add_argument("--max-paths", type=int, default=20_000_000)
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--reference-from", default=None, help="reuse the Monte Carlo reference of a saved data file")
    a = p.parse_args()
    skylut = os.environ.get("SKYLUT", "build/bin/skylut")
    saved = {}
    if a.reference_from:
        with open(a.reference_from) as f:
            saved = {r["sun_zenith_deg"]: r for r in json.load(f)["rows"]}
    with tempfile.TemporaryDirectory() as work:
        luts = {m: os.path.join(work, m) for m in ("single", "approx", "orders")}
        for m, d in luts.items():
            run([skylut, "bake", "--preset", "earth", "--multiple-scattering", "none" if m == "single" else m,
                 "--verify", "0", "--out", d, "-q"])
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            rows = list(pool.map(lambda z: evaluate(skylut, luts, z, a.target_error, a.max_paths,
                                                    saved.get(z) if a.reference_from else None),
                                 SUN_ZENITHS_DEG))
    data = {"atmosphere": "earth", "altitude_m": 0.0, "view_zenith_deg": 0.0, "channels": list(CHANNELS),
            "monte_carlo_target_error": a.target_error, "rows": rows}
    os.makedirs(os.path.dirname(a.data), exist_ok=True)
    with open(a.data + ".tmp", "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")
    os.replace(a.data + ".tmp", a.data)
    plot(rows, a.svg + ".tmp.svg")
    os.replace(a.svg + ".tmp.svg", a.svg)
    for r in rows:
        g = 1
        print("%5.1f deg: full %.3e (+-%.1f %%), orders %+.1f %%, approx %+.1f %%, single %+.1f %%" % (
            r["sun_zenith_deg"], r["full_reference"][g], 100 * r["full_standard_error"][g] / r["full_reference"][g],
            100 * (r["orders_tables"][g] / r["full_reference"][g] - 1),
            100 * (r["approx_tables"][g] / r["full_reference"][g] - 1), 100 * (r["single_reference"][g] / r["full_reference"][g] - 1)))


if __name__ == "__main__":
    main()
