#!/usr/bin/env bash
# Regenerates the screenshots of docs/viewer.md (docs/img/viewer_*.png, 960x540) by running
# `skylut view` headless under a private Xvfb with Mesa's software OpenGL, driven by a script
# (the format of docs/viewer.md "Scripts"). With --measure it also prints the frame times of
# docs/viewer.md "Frame times" (30 frames per mode, panels hidden, no vsync).
#
#   bash scripts/make_viewer_screenshots.sh [BUILD_DIR] [--measure]
#
# Needs: BUILD_DIR/bin/skylut built with the viewer, Xvfb (apt-get install xvfb), an OpenCL
# device for the bake (PoCL here). Exit 77 when Xvfb is missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
measure=0
for a in "$@"; do [ "$a" = "--measure" ] && measure=1; done
[ "$build" = "--measure" ] && build="$root/build"
exe="$build/bin/skylut"
[ -x "$exe" ] || { echo "make_viewer_screenshots: $exe not found (build skylut first)" >&2; exit 1; }
command -v Xvfb > /dev/null || { echo "make_viewer_screenshots: Xvfb not installed (apt-get install xvfb)" >&2; exit 77; }

work="$(mktemp -d)"
xvfb_pid=""
cleanup() { [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2> /dev/null; rm -rf "$work"; }
trap cleanup EXIT
# -displayfd: Xvfb picks a free display and writes its number once it accepts clients.
exec 9> "$work/display"
Xvfb -displayfd 9 -screen 0 1280x1024x24 -nolisten tcp -noreset > "$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || { echo "make_viewer_screenshots: Xvfb did not start" >&2; cat "$work/xvfb.log" >&2; exit 77; }
export DISPLAY=":$(head -n1 "$work/display")"
export MESA_SHADER_CACHE_DISABLE=true

img="$root/docs/img"
mkdir -p "$img"
# Frame by frame (a screenshot is taken after its frame is drawn): sunrise from the ground
# towards the sun; noon looking north, away from the sun; the view from space; the panel (two
# frames after it is shown: ImGui sizes auto-fit windows on their first frame); the error view.
cat > "$work/script.json" << JSON
{"events": [
  {"frame": 0, "set": "sun.elevation_deg", "value": 1.5},
  {"frame": 0, "set": "sun.azimuth_deg", "value": 90},
  {"frame": 0, "set": "camera.yaw_deg", "value": 80},
  {"frame": 0, "set": "camera.pitch_deg", "value": 4},
  {"frame": 0, "action": "screenshot", "path": "$img/viewer_sunrise.png"},
  {"frame": 1, "set": "sun.elevation_deg", "value": 60},
  {"frame": 1, "set": "sun.azimuth_deg", "value": 180},
  {"frame": 1, "set": "camera.yaw_deg", "value": 0},
  {"frame": 1, "set": "camera.pitch_deg", "value": 15},
  {"frame": 1, "action": "screenshot", "path": "$img/viewer_noon.png"},
  {"frame": 2, "set": "sun.elevation_deg", "value": 25},
  {"frame": 2, "set": "sun.azimuth_deg", "value": 90},
  {"frame": 2, "action": "space"},
  {"frame": 2, "set": "exposure.ev", "value": -1.5},
  {"frame": 2, "action": "screenshot", "path": "$img/viewer_space.png"},
  {"frame": 3, "action": "ground"},
  {"frame": 3, "set": "exposure.ev", "value": 0},
  {"frame": 3, "set": "sun.elevation_deg", "value": 6},
  {"frame": 3, "set": "camera.yaw_deg", "value": 90},
  {"frame": 3, "set": "camera.pitch_deg", "value": 5},
  {"frame": 3, "set": "ui.visible", "value": 1},
  {"frame": 5, "action": "screenshot", "path": "$img/viewer_panel.png"},
  {"frame": 6, "set": "ui.visible", "value": 0},
  {"frame": 6, "set": "sun.elevation_deg", "value": 20},
  {"frame": 6, "set": "camera.pitch_deg", "value": 10},
  {"frame": 6, "set": "view.mode", "value": 2},
  {"frame": 6, "set": "raymarch.view_steps", "value": 64},
  {"frame": 6, "set": "raymarch.light_steps", "value": 16},
  {"frame": 6, "action": "screenshot", "path": "$img/viewer_error.png"}
]}
JSON
"$exe" view --preset earth --width 960 --height 540 --frames 7 --no-ui --script "$work/script.json" \
  --log "$work/view.log"
grep -E "\[(error|warn)\]" "$work/view.log" && { echo "make_viewer_screenshots: see the log above" >&2; exit 1; }
ls -l "$img"/viewer_*.png

if [ "$measure" = 1 ]; then
  lut="$work/earth"
  "$exe" bake --preset earth --out "$lut" --quiet
  for size in 960x540 1280x720; do
    for mode in lut raymarch error; do
      "$exe" view --lut "$lut" --width "${size%x*}" --height "${size#*x}" --frames 30 --no-ui --no-vsync \
        --mode "$mode" --sun-elevation 20 --log "$work/measure.log" 2>&1 | tail -n1
    done
  done
  # With the panel (ImGui's draw lists on top of the sky).
  "$exe" view --lut "$lut" --width 960 --height 540 --frames 30 --no-vsync --sun-elevation 20 \
    --log "$work/measure.log" 2>&1 | tail -n1
fi
