#!/bin/bash
# The pictures of docs/accuracy.md "Multiple scattering": the earth preset's tables baked with
# each --multiple-scattering method (none, approx, orders), rendered per pixel from five views.
# usage: bash scripts/make_multiple_scattering_pictures.sh [SKYLUT] (default build/bin/skylut)
set -euo pipefail
cd "$(dirname "$0")/.."
skylut=${1:-build/bin/skylut}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for m in none approx orders; do
  "$skylut" bake --preset earth --multiple-scattering "$m" --verify 0 --out "$work/$m" -q
done
# name: camera altitude (m), view zenith, sun zenith, sun azimuth (deg)
views=("noon 2 60 30 0" "horizon 2 80 90 0" "noon20km 20000 90 30 0" "horizon20km 20000 90 90 0"
       "limb400km 400000 110 60 90")
for v in "${views[@]}"; do
  read -r name h view sun azimuth <<<"$v"
  for m in none approx orders; do
    "$skylut" render --lut "$work/$m" --width 320 --height 180 --projection perspective --fov 100 \
      --camera-altitude "$h" --view-zenith "$view" --sun-zenith "$sun" --sun-azimuth "$azimuth" \
      --out "docs/img/earth_ms_${name}_${m}.png" >/dev/null
  done
done
echo "wrote docs/img/earth_ms_{noon,horizon,noon20km,horizon20km,limb400km}_{none,approx,orders}.png"
