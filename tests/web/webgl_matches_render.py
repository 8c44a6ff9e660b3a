#!/usr/bin/env python3
"""The WebGL2 example (examples/webgl/) in headless Chromium against `skylut render`: bakes small
tables, exports them (`skylut export --format raw`), serves the page on 127.0.0.1, drives
Chromium (SwiftShader, no GPU) to draw a fixed view with the sun in it, and compares its linear
radiance with `skylut render --out FILE.exr` of the same view: median relative difference over
all pixels <= 1e-4, and over the sun disc's pixels too, the disc on the same pixels.
Saves the page's screenshot as webgl_screenshot.png in the working directory.
Standard library only (exr_stdlib.py reads render's EXR). Exit 0 pass, 1 fail, 77 skipped (no
chromium, no OpenCL device, no Vulkan device).

With --half the export is float16 (`skylut export --half`, RGBA16F textures): the same
comparison measures what half-float textures cost, against HALF_MEDIAN_TOLERANCE. With
--manual the page uses NEAREST textures and SKYLUT_MANUAL_FILTERING (the fallback without
OES_texture_float_linear), against the same 1e-4.

usage: webgl_matches_render.py SKYLUT_EXE GLSL_300ES_FILE EXAMPLE_DIR [--half] [--manual]"""
import array
import http.server
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading

SKIP = 77


def skip(why):
    print(f"skipped: {why}", file=sys.stderr)
    sys.exit(SKIP)


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exr_stdlib  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# The view: 256 x 128 pixels, 20 deg wide, looking 5 deg above the horizon towards the sun
# 4 deg above the horizon, from 1 km: the sun disc (0.2666 deg radius) covers about 40 pixels.
WIDTH, HEIGHT = 256, 128
VIEW = {"altitude": 1000, "view_zenith": 85, "view_azimuth": 0, "fov": 20, "sun_zenith": 86, "sun_azimuth": 0}
# Median relative difference allowed (docs: the runtime on two float32 GPUs; the issue's
# ANGLE measurement was 1.3e-7): 1e-4, the contract of the test.
MEDIAN_TOLERANCE = 1e-4
# float16 keeps 11 significant bits: a log texel ln(S H / d) of magnitude up to ~16 on a day sky
# is off by up to 16 x 2^-11 ~ 8e-3 in the log, i.e. relative 8e-3 in the radiance: the bound.
HALF_MEDIAN_TOLERANCE = 8e-3


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def read_exr_rgb(path):
    width, height, rows = exr_stdlib.read_rgb(path)
    if (width, height) != (WIDTH, HEIGHT):
        raise ValueError(f"{path}: {width} x {height}; expected {WIDTH} x {HEIGHT}")
    return rows


class Reports:
    def __init__(self):
        self.done = threading.Event()
        self.pixels = self.screenshot = self.error = None


def serve(site, reports):
    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *a, **k):
            super().__init__(*a, directory=site, **k)

        def log_message(self, *a):
            pass

        def do_POST(self):
            body = self.rfile.read(int(self.headers.get("Content-Length", 0)))
            if self.path.endswith("/pixels"):
                reports.pixels = body
            elif self.path.endswith("/screenshot"):
                reports.screenshot = body
                reports.done.set()
            elif self.path.endswith("/error"):
                reports.error = body.decode(errors="replace")
                reports.done.set()
            self.send_response(204)
            self.end_headers()

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def main():
    flags = sys.argv[4:]
    half, manual = "--half" in flags, "--manual" in flags
    if len(sys.argv) < 4 or any(f not in ("--half", "--manual") for f in flags):
        print(__doc__, file=sys.stderr)
        return 2
    skylut, glsl, example = sys.argv[1:4]
    tolerance = HALF_MEDIAN_TOLERANCE if half else MEDIAN_TOLERANCE
    if not CHROMIUM:
        skip("chromium is not installed (scripts/install_deps.sh installs it)")
    if run([skylut, "devices"]).returncode != 0:
        skip("no OpenCL device (skylut devices fails)")
    with tempfile.TemporaryDirectory() as tmp:
        lut, site = os.path.join(tmp, "lut"), os.path.join(tmp, "site")
        b = run([skylut, "bake", "-q", "--preset", "earth", "--out", lut, "--size-transmittance", "128x32",
                 "--size-scattering", "16x32x16x8", "--samples", "16", "--transmittance-samples", "32"])
        if b.returncode != 0:
            print(b.stderr, file=sys.stderr)
            return 1
        ref = os.path.join(tmp, "render.exr")
        args = ["--lut", lut, "--width", str(WIDTH), "--height", str(HEIGHT), "--projection", "perspective",
                "--camera-altitude", str(VIEW["altitude"]), "--view-zenith", str(VIEW["view_zenith"]),
                "--view-azimuth", str(VIEW["view_azimuth"]), "--fov", str(VIEW["fov"]),
                "--sun-zenith", str(VIEW["sun_zenith"]), "--sun-azimuth", str(VIEW["sun_azimuth"]), "-q"]
        r = run([skylut, "render", "--out", ref] + args)
        if r.returncode != 0:
            skip(f"skylut render fails (no Vulkan device?): {r.stderr.strip()}")
        no_disc = os.path.join(tmp, "render_no_disc.exr")
        if run([skylut, "render", "--out", no_disc, "--no-sun-disc"] + args).returncode != 0:
            return 1
        shutil.copytree(example, site)
        shutil.copy(glsl, os.path.join(site, "skylut_glsl300es.glsl"))
        e = run([skylut, "export", "-q", lut, "--format", "raw", "--out", os.path.join(site, "export")] +
                (["--half"] if half else []))
        if e.returncode != 0:
            print(e.stderr, file=sys.stderr)
            return 1

        reports = Reports()
        server = serve(site, reports)
        base = f"http://127.0.0.1:{server.server_address[1]}"
        url = (f"{base}/index.html?width={WIDTH}&height={HEIGHT}&report={base}/report&" +
               ("filtering=manual&" if manual else "") +
               "&".join(f"{k}={v}" for k, v in VIEW.items()))
        browser = subprocess.Popen(
            [CHROMIUM, "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
             "--ignore-gpu-blocklist", "--no-first-run", f"--user-data-dir={os.path.join(tmp, 'profile')}", url],
            stdout=subprocess.DEVNULL, stderr=open(os.path.join(tmp, "chromium.log"), "w"))
        try:
            finished = reports.done.wait(timeout=240)
        finally:
            browser.terminate()
            try:
                browser.wait(timeout=20)
            except subprocess.TimeoutExpired:
                browser.kill()
            server.shutdown()
        if not finished:
            print("the page reported nothing within 240 s; chromium's log:", file=sys.stderr)
            print(open(os.path.join(tmp, "chromium.log")).read()[-3000:], file=sys.stderr)
            return 1
        if reports.error:
            print(f"the page failed: {reports.error}", file=sys.stderr)
            return 1
        name = "webgl_screenshot" + ("_half" if half else "") + ("_manual" if manual else "") + ".png"
        with open(name, "wb") as f:
            f.write(reports.screenshot)

        values = array.array("f")
        values.frombytes(reports.pixels)
        if sys.byteorder != "little":
            values.byteswap()
        if len(values) != WIDTH * HEIGHT * 4:
            print(f"the page sent {len(values)} floats; expected {WIDTH * HEIGHT * 4}", file=sys.stderr)
            return 1
        want, sky_only = read_exr_rgb(ref), read_exr_rgb(no_disc)
        rel, rel_disc, disc_pixels, differing = [], [], 0, 0
        # A pixel shows the disc where it is brighter than the sky without it by more than the
        # sky's own difference can explain: 1e-3 for float textures (10x their median bound),
        # the half bound for half textures, whose sky alone differs by up to ~2e-3 (measured);
        # the disc is thousands of times brighter than the sky, so either finds it.
        disc_margin = max(1e-3, tolerance)
        for y in range(HEIGHT):
            for x in range(WIDTH):
                k = 4 * (y * WIDTH + x)
                web = values[k:k + 3]
                w, s = want[y][x], sky_only[y][x]
                r = [abs(a - b) / max(abs(b), 1e-30) for a, b in zip(web, w)]
                rel.extend(r)
                disc = any(b > c * (1 + disc_margin) for b, c in zip(w, s))  # render drew the disc here
                web_disc = any(a > c * (1 + disc_margin) for a, c in zip(web, s))
                if disc:
                    disc_pixels += 1
                    rel_disc.extend(r)
                differing += disc != web_disc
        rel.sort()
        median_all = statistics.median(rel)
        median_disc = statistics.median(rel_disc) if rel_disc else float("inf")
        print(f"pixels {WIDTH}x{HEIGHT}: median relative difference {median_all:.3g}, p99 "
              f"{rel[int(0.99 * (len(rel) - 1))]:.3g}, max {rel[-1]:.3g}; sun disc {disc_pixels} pixels, "
              f"median {median_disc:.3g}, {differing} pixels with the disc in one image only")
        ok = True
        if not median_all <= tolerance:
            print(f"FAIL: median relative difference {median_all:.3g} > {tolerance}", file=sys.stderr)
            ok = False
        if not disc_pixels or not median_disc <= tolerance:
            print(f"FAIL: sun disc median relative difference {median_disc:.3g} ({disc_pixels} pixels)",
                  file=sys.stderr)
            ok = False
        # Pixels on the disc's rim may flip (nu within float rounding of cos a): at most the
        # rim, 2 pi r pixels for a disc of radius r = sqrt(area / pi).
        rim = 2 * math.pi * math.sqrt(max(disc_pixels, 1) / math.pi)
        if differing > rim:
            print(f"FAIL: {differing} pixels have the disc in one image only (rim {rim:.0f})", file=sys.stderr)
            ok = False
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
