#!/usr/bin/env bash
# CTest install.consumer_matches_render (tests/CMakeLists.txt): skylut as an engine gets it.
#   run_consumer_test.sh BUILD_DIR SOURCE_DIR COMPARE_EXR VERSION CXX_COMPILER
# 1. `cmake --install BUILD_DIR` into a temporary prefix, then the prefix is moved: everything
#    below must work from where it ends up (relocatable), and no installed text file may name
#    the staging prefix, the build or the source tree.
# 2. The installed `skylut --version` prints VERSION.
# 3. The package's components (tests/consumer/reader_only: the format reader needs no OpenCL
#    or Vulkan) and the pkg-config file (a reader built with nothing but pkg-config).
# 4. examples/consumer, configured against the moved prefix, renders a view of tables the
#    installed skylut bakes; `skylut render` renders the same view; compare_exr compares them
#    texel for texel. A render with the sun 10 deg away must fail the same comparison.
# Exit 77 (CTest SKIP_RETURN_CODE) where no OpenCL device (bake) or no Vulkan device exists.
# SKYLUT_CONSUMER_FLAGS: compile and link flags for what is built against the install (the
# sanitizer flags of a SKYLUT_SANITIZE build, whose archives need their runtimes).
set -euo pipefail
build=$(cd "$1" && pwd)
source_dir=$(cd "$2" && pwd)
compare=$3
version=$4
cxx=$5
flags=${SKYLUT_CONSUMER_FLAGS:-}

work=$(mktemp -d "${TMPDIR:-/tmp}/skylut-consumer.XXXXXX")
# SKYLUT_KEEP_WORK=1 keeps the prefix, builds and images for a look afterwards.
if [[ ${SKYLUT_KEEP_WORK:-0} == 1 ]]; then echo "work directory: $work"; else trap 'rm -rf "$work"' EXIT; fi
step() { echo "== $*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }

step "install into a staging prefix, then move it"
cmake --install "$build" --prefix "$work/staged" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
mv "$work/staged" "$work/prefix"
prefix=$work/prefix
for f in bin/skylut include/skylut/runtime_cpp/engine_tables.hpp include/skylut/version.hpp include/skylut_math/shared_math.hpp \
         include/skylut_math/mapping.glsl share/skylut/glsl/skylut.glsl share/skylut/glsl/skylut_math/skylut_math.glsl \
         share/skylut/glsl/skylut_glsl330.glsl share/skylut/glsl/skylut_glsl300es.glsl share/skylut/glsl/skylut_glsl450.glsl \
         share/doc/skylut/README.md share/doc/skylut/CHANGELOG.md share/doc/skylut/docs/integrating.md; do
  [[ -f $prefix/$f ]] || fail "not installed: $f"
done
libdir=$(dirname "$(find "$prefix" -name skylutConfig.cmake -print -quit)")/../..
[[ -f $libdir/libskylut_runtime_cpp.a ]] || fail "no libskylut_runtime_cpp.a next to the package config"
# Text files only: archives and the executable may carry paths in their debug info.
leaks=$(grep -rlF -e "$work/staged" -e "$build" -e "$source_dir" "$prefix" \
          --include='*.cmake' --include='*.pc' --include='*.hpp' --include='*.glsl' || true)
[[ -z $leaks ]] || fail "installed files name the build, source or staging tree: $leaks"

step "installed skylut --version"
got=$("$prefix/bin/skylut" --version)
[[ $got == "skylut $version" ]] || fail "skylut --version printed '$got', expected 'skylut $version'"

step "package components (reader_only)"
cmake -S "$source_dir/tests/consumer/reader_only" -B "$work/reader_only" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_CXX_COMPILER="$cxx" >"$work/reader_only.log" 2>&1 \
  || { cat "$work/reader_only.log"; fail "reader_only configure"; }

"$prefix/bin/skylut" devices >/dev/null 2>&1 || skip "no OpenCL device: \`skylut devices\` exits non-zero (the bake needs one)"
step "bake small tables with the installed skylut"
lut=$work/lut
"$prefix/bin/skylut" bake --preset earth --out "$lut" --size-transmittance 64x16 --size-scattering 8x16x16x8 -q

step "pkg-config reader"
export PKG_CONFIG_PATH="$libdir/pkgconfig"
[[ $(pkg-config --modversion skylut) == "$version" ]] || fail "pkg-config --modversion skylut != $version"
# shellcheck disable=SC2046  # pkg-config's flags are meant to be split
# shellcheck disable=SC2086  # so are the extra flags
"$cxx" -std=c++20 -O1 $flags -o "$work/pkgconfig_reader" "$source_dir/tests/consumer/pkgconfig_reader.cpp" \
  $(pkg-config --cflags --libs skylut)
got=$("$work/pkgconfig_reader" "$lut")
want="transmittance 64x16 scattering 128x16x8 params 208 schema 3"
[[ $got == "$want" ]] || fail "pkgconfig_reader printed '$got', expected '$want'"

# The view: the low sun from 2 m, ground rays in the lower part of the image. Odd sizes put a
# pixel centre on the image centre, where the sun is: the sun disc is compared too.
camera=(--width 97 --height 65 --camera-altitude 2 --view-zenith 85 --view-azimuth 90 --fov 90)
view=("${camera[@]}" --sun-zenith 85 --sun-azimuth 90)
step "skylut render of the view"
if ! "$prefix/bin/skylut" render --lut "$lut" --out "$work/render.exr" --projection perspective "${view[@]}" -q \
     2>"$work/render.err"; then
  grep -q "no Vulkan device" "$work/render.err" && skip "skylut render: $(cat "$work/render.err")"
  cat "$work/render.err"; fail "skylut render"
fi

step "configure and build examples/consumer against the moved prefix"
cmake -S "$source_dir/examples/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_CXX_COMPILER="$cxx" \
      -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >"$work/consumer-configure.log" 2>&1 \
  || { cat "$work/consumer-configure.log"; fail "consumer configure"; }
found=$(sed -n 's/^skylut_DIR:PATH=//p' "$work/consumer/CMakeCache.txt")
[[ $(cd "$found" && pwd) == "$(cd "$libdir/cmake/skylut" && pwd)" ]] || fail "the consumer found skylut in $found"
cmake --build "$work/consumer" --parallel 2 >"$work/consumer-build.log" 2>&1 \
  || { cat "$work/consumer-build.log"; fail "consumer build"; }
got=$("$work/consumer/skylut_consumer" --version)
[[ $got == "skylut $version (package $version, table schema 3)" ]] || fail "skylut_consumer --version: '$got'"

step "the consumer's image"
rc=0
"$work/consumer/skylut_consumer" --lut "$lut" --out "$work/consumer.exr" "${view[@]}" || rc=$?
[[ $rc == 77 ]] && skip "skylut_consumer found no Vulkan device"
[[ $rc == 0 ]] || fail "skylut_consumer exited $rc"

# Tolerance (docs/integrating.md "The worked example"): both images evaluate the same runtime
# functions on the same device from the same float inputs, so they agree exactly unless the
# driver compiles the two shaders' float expressions differently (contraction, reordering):
# measured 0 on lavapipe; 1e-5 allows ~100 float ulps of such reordering through the runtime's
# exp/log chain, five times below the GPU-vs-CPU-sampler agreement (5.1e-5) and 100 times
# below the tables' own error. floor: 1e-3 x the median radiance (ground seen from 2 m).
step "compare with skylut render"
"$compare" "$work/consumer.exr" "$work/render.exr" --tolerance 1e-5 || fail "the consumer's image differs from skylut render's"

step "negative control: the same comparison must fail for another sun"
"$prefix/bin/skylut" render --lut "$lut" --out "$work/other_sun.exr" --projection perspective "${camera[@]}" \
  --sun-zenith 85 --sun-azimuth 100 -q
if "$compare" "$work/consumer.exr" "$work/other_sun.exr" --tolerance 1e-5 >"$work/negative.json"; then
  cat "$work/negative.json"; fail "compare_exr accepted an image of another view"
fi
echo "rejected as expected: $(cat "$work/negative.json")"
echo "PASS: the out-of-tree consumer renders what skylut render renders"
