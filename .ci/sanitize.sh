#!/usr/bin/env bash
# CI leg: the library test suites built with AddressSanitizer + UndefinedBehaviorSanitizer
# (SKYLUT_SANITIZE, GCC) in build-asan/, run with CTest (docs/testing.md "Sanitizers").
# What runs: the in-process suites of every library that parses or computes (labels unit,
# stress, fuzz, opencl: atmosphere JSON, EXR tables, manifest, profiles, sampler, reference,
# generator host code, fuzz regressions). Left out to keep CI well under 30 minutes (the
# main leg runs them unsanitized): the suites that start the `skylut` executable (cli), the
# Vulkan suites (vulkan: lavapipe under ASan is slow, and Mesa 22.3 leaks 128 bytes per
# instance inside the driver, which no LSan suppression can name) and the install test.
#   SKYLUT_ASAN_BUILD   build directory (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SKYLUT_ASAN_BUILD:-build-asan}
targets=(skylut_unit_tests skylut_lut_tests skylut_sampler_tests skylut_opencl_tests
         skylut_exr_reader_only skylut_stress_reference_tests skylut_stress_shared_math_tests
         skylut_stress_tables_tests skylut_fuzz_replay_atmosphere_json skylut_fuzz_replay_exr_table
         skylut_fuzz_regression_tests)
start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKYLUT_SANITIZE=ON \
  -DSKYLUT_BUILD_BENCHMARKS=OFF -DSKYLUT_BUILD_VIEWER=OFF >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]}"
built=$(date +%s)
# halt_on_error / abort_on_error: the first report fails the test; UBSan already aborts
# (-fno-sanitize-recover=undefined).
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# PoCL's compiler (LLVM) leaks on a cold kernel cache: suppressed by module (.ci/lsan.supp).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/.ci/lsan.supp:print_suppressions=0}
status=0
ctest --test-dir "$build" --output-on-failure -j2 -L "unit|stress|fuzz|opencl" -LE "vulkan|cli|install" \
  || status=1
echo "sanitize: build $((built - start)) s, tests $(( $(date +%s) - built )) s" >&2
exit $status
