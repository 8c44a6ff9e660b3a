#!/usr/bin/env bash
# Re-makes the pictures of docs/pictures.md into docs/img/ with `skylut render`, and prints the
# --compare statistics of the error maps (docs/pictures.md quotes them). Run from the
# repository root after a build; needs a Vulkan device (lavapipe works) and an OpenCL device
# for the bakes. SKYLUT=path/to/skylut overrides build/bin/skylut. Takes a few minutes on two
# CPU cores, nearly all of it the reference of the error maps.
set -euo pipefail
cd "$(dirname "$0")/.."
skylut=${SKYLUT:-build/bin/skylut}
img=docs/img
mkdir -p "$img"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The default tables of both presets, baked once (every picture below reads them).
"$skylut" bake --preset earth --out "$work/earth" -q
"$skylut" bake --preset seed --out "$work/seed" -q

wide="--width 640 --height 360 --projection perspective"
render() {  # render NAME ARGS...: one picture into docs/img/NAME.png
  local name=$1
  shift
  echo "make_pictures: $name" >&2
  "$skylut" render --out "$img/$name.png" -q "$@"
}
compare() {  # compare NAME ARGS...: docs/img/NAME_error.png, statistics on stdout
  local name=$1
  shift
  echo "make_pictures: ${name}_error (--compare)" >&2
  "$skylut" render --out "$work/$name.png" --compare --json -q "$@" > "$work/$name.json"
  cp "$work/${name}_error.png" "$img/${name}_error.png"
  python3 - "$work/$name.json" "$name" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
c = j["compare"]
m = c["max_at"]
print("%s: %s, %d pixels; relative error median %.2e, p99 %.2e, max %.2e at pixel (%d, %d): view zenith "
      "%.3f deg, azimuth from the sun %.3f deg; reference %.1f s" % (sys.argv[2], j["method"], c["count"], c["median"],
      c["p99"], c["max"], m["x_px"], m["y_px"], m["view_zenith_deg"], m["azimuth_deg"], c["reference_s"]))
PY
}
timing() {  # timing LABEL ARGS...: GPU ns per pixel (median of 5 dispatches) on stdout
  local label=$1
  shift
  "$skylut" render --out "$work/timing.png" --json -q --repeat 5 "$@" |
    python3 -c 'import json,sys; j=json.load(sys.stdin); print("%s: %s, %s ns/pixel (%s ms for %d pixels) on %s"
      % (sys.argv[1], j["method"], j["ns_per_pixel"], j["gpu_ms"], j["pixels"], j["device"]))' "$label"
}

# Earth (`earth` preset, default tables). Sunrise: the sun 2 deg above the eastern horizon,
# looking at it; noon: the sun 60 deg up in the south, looking at it.
sunrise="$wide --camera-altitude 2 --view-zenith 80 --view-azimuth 90 --sun-zenith 88 --sun-azimuth 90"
noon="$wide --camera-altitude 2 --view-zenith 55 --view-azimuth 180 --sun-zenith 30 --sun-azimuth 180"
render earth_sunrise --lut "$work/earth" $sunrise
render earth_noon --lut "$work/earth" $noon
render earth_limb_400km --lut "$work/earth" $wide --camera-altitude 400000 --view-zenith 105 --fov 70 \
  --sun-zenith 60 --sun-azimuth 90
render earth_from_20000km --lut "$work/earth" $wide --camera-altitude 20000000 --view-zenith 180 --fov 60 \
  --sun-zenith 50 --sun-azimuth 90
render earth_allsky --lut "$work/earth" --width 400 --height 400 --projection fisheye --camera-altitude 2 \
  --view-azimuth 180 --sun-zenith 60 --sun-azimuth 135

# The ground lit by the sun and the sky (docs/pictures.md "The ground"): from 20 m, looking
# 20 deg below the horizon away from the sun, in the afternoon and at dusk.
ground="$wide --camera-altitude 20 --view-zenith 95 --fov 100 --view-azimuth 0 --sun-azimuth 180"
render earth_ground_afternoon --lut "$work/earth" $ground --sun-zenith 60 --ground-albedo atmosphere
render earth_ground_dusk --lut "$work/earth" $ground --sun-zenith 92 --ground-albedo atmosphere --exposure 4
render earth_ground_dusk_unlit --lut "$work/earth" $ground --sun-zenith 92 --exposure 4

# Smutny 2021's three figures with the `seed` preset: sunrise, day, green-only scattering.
render seed_sunrise --lut "$work/seed" $wide --camera-altitude 2 --view-zenith 80 --sun-zenith 88
render seed_day --lut "$work/seed" $wide --camera-altitude 2 --view-zenith 70 --sun-zenith 45
render seed_green --lut "$work/seed" $wide --camera-altitude 2 --view-zenith 70 --sun-zenith 45 --channel g

# Error maps against the reference: the tables at noon and with the sun 2 deg up (the views of
# earth_noon and earth_sunrise), and Smutny 2021's 16 x 8 ray-march at noon for scale.
compare earth_noon --lut "$work/earth" $noon
compare earth_sunrise --lut "$work/earth" $sunrise
compare earth_noon_raymarch --lut "$work/earth" --method raymarch $noon
cp "$work/earth_noon_raymarch.png" "$img/earth_noon_raymarch.png"

# Twilight error maps (docs/pictures.md "Twilight"): the sun on the horizon (zenith 90 deg) and
# 3 deg below it (93 deg), from 10 m and from 5 km, looking toward the sun and away from it; the
# image centre 6 deg above the horizon, so the horizon and the ground below it are in view.
for sun in 90 93; do
  for alt in 10 5000; do
    for look in toward away; do
      az=$([ "$look" = toward ] && echo 0 || echo 180)
      compare "twilight_sun${sun}_${alt}m_${look}" --lut "$work/earth" --width 480 --height 160 \
        --projection perspective --camera-altitude "$alt" --view-zenith 84 --view-azimuth "$az" --fov 90 \
        --sun-zenith "$sun" --sun-azimuth 0
    done
  done
done

# GPU cost of the noon view: tables (both filterings) against Smutny 2021's ray-march.
timing "noon 640x360, tables" --lut "$work/earth" $noon
timing "noon 640x360, tables, manual filtering" --lut "$work/earth" --filtering manual $noon
timing "noon 640x360, ray-march 16x8" --lut "$work/earth" --method raymarch $noon
timing "noon 640x360, ray-march 64x16" --lut "$work/earth" --method raymarch --steps 64x16 $noon
ls -l "$img" >&2
