#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the main job on the
# embedded default (Earth): bake the tables with OpenCL into out/earth, validate them, render
# previews with the GLSL runtime on Vulkan (lavapipe without a GPU) into out/previews, and
# print the sky for a few view directions, table-sampled next to the double reference
# (examples/earth_directions.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$(nproc)"
skylut=build/bin/skylut
$skylut bake --preset earth --out out/earth
$skylut check out/earth
mkdir -p out/previews
view="--lut out/earth --width 640 --height 360 --projection perspective --camera-altitude 2 -q"
$skylut render $view --out out/previews/noon.png --view-zenith 55 --view-azimuth 180 \
  --sun-zenith 30 --sun-azimuth 180
$skylut render $view --out out/previews/sunrise.png --view-zenith 80 --view-azimuth 90 \
  --sun-zenith 88 --sun-azimuth 90
$skylut render --lut out/earth --out out/previews/allsky.png --width 400 --height 400 \
  --projection fisheye --camera-altitude 2 --sun-zenith 60 --sun-azimuth 135 -q
$skylut render --lut out/earth --out out/previews/noon.exr --width 640 --height 360 \
  --projection perspective --camera-altitude 2 --view-zenith 55 --view-azimuth 180 \
  --sun-zenith 30 --sun-azimuth 180 -q
echo "quickstart: previews in out/previews/ (noon.png, sunrise.png, allsky.png; noon.exr linear)" >&2
echo "quickstart: preset 'earth', one JSON line per direction (reference and lut_* values):" >&2
$skylut eval --lut out/earth --input examples/earth_directions.csv --quiet
