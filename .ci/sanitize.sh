#!/usr/bin/env bash
# CI leg: the test suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# (SKYLUT_SANITIZE, GCC) in build-asan/, run with CTest (docs/testing.md "Sanitizers").
#   SKYLUT_ASAN_EXCLUDE CTest label regex left out (default "install": the package test
#                       installs and compiles a consumer, nothing for a sanitizer to watch)
#   SKYLUT_ASAN_BUILD   build directory (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SKYLUT_ASAN_BUILD:-build-asan}
exclude=${SKYLUT_ASAN_EXCLUDE-install}
start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKYLUT_SANITIZE=ON \
  -DSKYLUT_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --parallel "$(nproc)"
built=$(date +%s)
# halt_on_error / abort_on_error: the first report fails the test; UBSan already aborts
# (-fno-sanitize-recover=undefined). Two passes: everything without a Vulkan device with leak
# checks on (PoCL needs no exception), then the `vulkan` suites with detect_leaks=0: Mesa 22.3's
# lavapipe leaks 128 bytes per instance inside the driver, unloaded by exit, so no LSan
# suppression can name it (the same exception tests/CMakeLists.txt makes for
# skylut_vulkan_tests; here it also covers the suites that start `skylut render` / `bench`).
asan=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
skip=vulkan${exclude:+|$exclude}
status=0
ASAN_OPTIONS=$asan ctest --test-dir "$build" --output-on-failure -j2 -LE "$skip" || status=1
tested=$(date +%s)
ASAN_OPTIONS=$asan:detect_leaks=0 ctest --test-dir "$build" --output-on-failure -j2 -L vulkan \
  ${exclude:+-LE "$exclude"} || status=1
echo "sanitize: build $((built - start)) s, tests without Vulkan $((tested - built)) s, Vulkan suites" \
     "$(( $(date +%s) - tested )) s (left out: ${exclude:-nothing})" >&2
exit $status
