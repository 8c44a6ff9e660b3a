#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the main job on the
# embedded default (Earth): bake the tables with OpenCL into out/earth, validate them, and
# print the sky for a few view directions, table-sampled next to the double reference
# (examples/earth_directions.csv). Rendered previews arrive with the GLSL runtime.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$(nproc)"
build/bin/skylut bake --preset earth --out out/earth
build/bin/skylut check out/earth
echo "quickstart: preset 'earth', one JSON line per direction (reference and lut_* values):" >&2
build/bin/skylut eval --lut out/earth --input examples/earth_directions.csv --quiet
