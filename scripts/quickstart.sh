#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the main job on the
# embedded default (Earth). Until the table generator lands, the main job evaluates the
# double-precision reference sky for a few view directions (examples/earth_directions.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$(nproc)"
echo "quickstart: reference sky of preset 'earth' (one JSON line per direction):" >&2
build/bin/skylut eval --preset earth --input examples/earth_directions.csv
