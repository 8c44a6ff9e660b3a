#!/usr/bin/env bash
# CI leg: the libFuzzer targets of fuzz/ (clang-15, ASan + UBSan) in build-fuzz/, each run for
# a bounded time from its committed corpus (docs/testing.md "Fuzzing").
#   SKYLUT_FUZZ_SECONDS  seconds per target (default 60)
#   SKYLUT_FUZZ_BUILD    build directory (default build-fuzz)
#   SKYLUT_FUZZ_CXX      compiler (default clang++-15)
# The committed corpus is read only: new inputs go to a scratch directory. A crash leaves its
# input in $SKYLUT_FUZZ_BUILD/artifacts/TARGET/ and fails the leg; add it to
# fuzz/regressions/TARGET/ (replayed by ctest `fuzz.replay_TARGET` in every build) with the fix.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${SKYLUT_FUZZ_SECONDS:-60}
build=${SKYLUT_FUZZ_BUILD:-build-fuzz}
cxx=${SKYLUT_FUZZ_CXX:-clang++-15}
start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DSKYLUT_BUILD_FUZZERS=ON -DSKYLUT_SANITIZE=ON -DSKYLUT_BUILD_TESTS=OFF \
  -DSKYLUT_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target skylut_fuzz_atmosphere_json skylut_fuzz_exr_table
echo "fuzz: build $(( $(date +%s) - start )) s" >&2
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for target in atmosphere_json exr_table; do
  scratch=$(mktemp -d)
  artifacts="$build/artifacts/$target"
  mkdir -p "$artifacts"
  log="$build/artifacts/$target.log"
  rc=0
  # The regression inputs first, once each, under clang's sanitizers (which also check float to
  # integer conversions, unlike GCC's -fsanitize=undefined in the replay tests).
  regressions=(fuzz/regressions/"$target"/*)
  if [ -e "${regressions[0]}" ]; then
    "$build/fuzz/skylut_fuzz_$target" "${regressions[@]}" >"$log" 2>&1 || rc=$?
  fi
  # Then fuzzing. -rss_limit_mb / -malloc_limit_mb: a reader that needs more than 2 GiB for a
  # small file is a finding too (1.8 KB tables did, fuzz/regressions/exr_table/). -timeout: an
  # input that takes 10 s is a hang.
  if [ "$rc" -eq 0 ]; then
    "$build/fuzz/skylut_fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
      "$scratch" "fuzz/corpus/$target" >>"$log" 2>&1 || rc=$?
  fi
  tail -n 30 "$log"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $target failed (exit $rc); input in $artifacts/, log $log" >&2
    status=1
  fi
  rm -rf "$scratch"
done
echo "fuzz: done in $(( $(date +%s) - start )) s" >&2
exit $status
