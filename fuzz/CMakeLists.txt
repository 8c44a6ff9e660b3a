# libFuzzer targets (docs/testing.md "Fuzzing"): the atmosphere JSON reader and the EXR table
# reader, built with clang (libFuzzer ships with it: Debian 12's clang-15 has
# libclang_rt.fuzzer) and ASan + UBSan. Configure a separate build for them:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-15 -DSKYLUT_BUILD_FUZZERS=ON \
#         -DSKYLUT_SANITIZE=ON -DSKYLUT_BUILD_TESTS=OFF -DSKYLUT_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz --target skylut_fuzz_atmosphere_json skylut_fuzz_exr_table
# .ci/fuzz.sh does that and runs each target for a bounded time from the corpus in
# fuzz/corpus/. The corpus is also replayed as ordinary tests in every build (tests/stress/),
# which also builds skylut_make_exr_corpus, the tool that wrote the seed tables.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SKYLUT_BUILD_FUZZERS needs clang for libFuzzer "
                      "(-DCMAKE_CXX_COMPILER=clang++-15); this is ${CMAKE_CXX_COMPILER_ID}")
endif()
if(NOT SKYLUT_SANITIZE)
  message(WARNING "SKYLUT_BUILD_FUZZERS without SKYLUT_SANITIZE: the fuzzers find crashes only, "
                  "no memory errors or undefined behaviour")
endif()

# Coverage instrumentation for every skylut library the targets reach (they all use
# skylut_compile_options), so libFuzzer sees their branches.
target_compile_options(skylut_compile_options INTERFACE -fsanitize=fuzzer-no-link)

add_executable(skylut_fuzz_atmosphere_json fuzz_atmosphere_json.cpp)
target_link_libraries(skylut_fuzz_atmosphere_json PRIVATE skylut_atmosphere skylut_compile_options)
target_link_options(skylut_fuzz_atmosphere_json PRIVATE -fsanitize=fuzzer)

add_executable(skylut_fuzz_exr_table fuzz_exr_table.cpp)
target_link_libraries(skylut_fuzz_exr_table PRIVATE skylut_runtime_cpp skylut_atmosphere
  skylut_compile_options)
target_link_options(skylut_fuzz_exr_table PRIVATE -fsanitize=fuzzer)
