#!/usr/bin/env bash
# Bakes small tables (float, and half with zip) and reads them with PyPI's OpenEXR under
# three.js EXRLoader's rules (check_plain_channels.py), and lists them with oiiotool where it is
# installed (OpenImageIO). Exit 77 (skipped) without an OpenCL
# device or without the OpenEXR module; the message says which.
# usage: run_check.sh SKYLUT_EXE PYTHON SCRIPT_DIR
set -u
skylut=$1 python=$2 here=$3
if ! "$skylut" devices >/dev/null 2>&1; then
  echo "skipped: no OpenCL device (skylut devices fails)" >&2
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
small="--size-transmittance 64x16 --size-scattering 8x16x8x4 --samples 16 --transmittance-samples 32 -q"
for variant in "" "--half --compression zip" "--profile no-mie"; do
  dir="$tmp/lut"
  rm -rf "$dir"
  # shellcheck disable=SC2086
  "$skylut" bake --preset earth --out "$dir" $small $variant || exit 1
  "$python" "$here/check_plain_channels.py" "$dir" || exit $?
  # OpenImageIO (what Blender and most DCC tools use) sees plain R, G, B too, where installed.
  if command -v oiiotool >/dev/null 2>&1; then
    for f in "$dir"/*.exr; do
      if ! oiiotool --info -v "$f" | grep -q "channel list: R, G, B$"; then
        echo "$f: OpenImageIO does not list the channels as R, G, B:" >&2
        oiiotool --info -v "$f" | grep "channel list" >&2
        exit 1
      fi
    done
  fi
done
