#!/bin/bash
# The pictures of docs/accuracy.md "Multiple scattering": the earth preset's tables baked with
# each --multiple-scattering method (none, approx, orders), rendered per pixel from twelve views:
# noon, the sun on the horizon and 4 and 8 deg below it, from the ground, 20 km and 400 km.
# usage: bash scripts/make_multiple_scattering_pictures.sh [SKYLUT] (default build/bin/skylut)
set -euo pipefail
cd "$(dirname "$0")/.."
skylut=${1:-build/bin/skylut}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for m in none approx orders; do
  "$skylut" bake --preset earth --multiple-scattering "$m" --verify 0 --out "$work/$m" -q
done
# name: camera altitude (m), view zenith, sun zenith, sun azimuth (deg), exposure (EV): the blue
# hour's sky is 2^-6 (sun 4 deg below the horizon) to 2^-13 (8 deg) of the day's.
views=("noon 2 60 30 0 0" "horizon 2 80 90 0 0" "bluehour4 2 60 94 0 6" "bluehour8 2 60 98 0 12"
       "noon20km 20000 90 30 0 0" "horizon20km 20000 90 90 0 0" "bluehour4_20km 20000 90 94 0 6"
       "bluehour8_20km 20000 90 98 0 12" "limb400km 400000 110 60 90 0" "horizon400km 400000 110 90 90 0"
       "bluehour4_400km 400000 110 94 90 6" "bluehour8_400km 400000 110 98 90 12")
names=()
for v in "${views[@]}"; do
  read -r name h view sun azimuth ev <<<"$v"
  names+=("$name")
  for m in none approx orders; do
    "$skylut" render --lut "$work/$m" --width 320 --height 180 --projection perspective --fov 100 \
      --camera-altitude "$h" --view-zenith "$view" --sun-zenith "$sun" --sun-azimuth "$azimuth" \
      --exposure "$ev" --out "docs/img/earth_ms_${name}_${m}.png" >/dev/null
  done
done
echo "wrote docs/img/earth_ms_{$(IFS=,; echo "${names[*]}")}_{none,approx,orders}.png"
