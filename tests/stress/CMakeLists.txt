# The stress suite (docs/testing.md): geometry and parameter extremes through the
# reference, the shared math in float32, the baked tables, the CPU sampler and the GLSL
# runtime. Label `stress` on every test (`ctest -L stress`), plus `opencl` / `vulkan` where a
# test needs that device (those skip with a message where it is missing, like the suites in
# tests/CMakeLists.txt). Labels are set through CTest include files because
# gtest_discover_tests splits list-valued properties (CMake 3.25).
# An optional third argument is the tests' ENVIRONMENT (a list, for the same reason).
function(skylut_stress_labels target labels)
  set(_env "")
  if(ARGC GREATER 2)
    set(_env " ENVIRONMENT \"${ARGV2}\"")
  endif()
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake"
    "if(${target}_TESTS)\n"
    "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${labels}\"${_env})\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
    "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
endfunction()

add_executable(skylut_stress_reference_tests test_stress_reference.cpp)
target_link_libraries(skylut_stress_reference_tests PRIVATE skylut_reference skylut_atmosphere
  skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_stress_reference_tests PROPERTIES LABELS stress DISCOVERY_TIMEOUT 60)

add_executable(skylut_stress_shared_math_tests test_stress_shared_math.cpp)
target_link_libraries(skylut_stress_shared_math_tests PRIVATE skylut_atmosphere skylut_reference
  skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_stress_shared_math_tests PROPERTIES LABELS stress DISCOVERY_TIMEOUT 60)

# The tables and the CPU sampler: bakes in-process (labels stress;opencl).
add_executable(skylut_stress_tables_tests test_stress_tables.cpp)
target_link_libraries(skylut_stress_tables_tests PRIVATE skylut_runtime_cpp skylut_generator
  skylut_reference skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_stress_tables_tests PROPERTIES DISCOVERY_TIMEOUT 60)
skylut_stress_labels(skylut_stress_tables_tests "stress;opencl")

# The GLSL runtime on Vulkan against the CPU sampler (labels stress;vulkan;opencl).
add_executable(skylut_stress_runtime_tests test_stress_runtime.cpp)
target_link_libraries(skylut_stress_runtime_tests PRIVATE skylut_render skylut_generator
  skylut_runtime_cpp skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_stress_runtime_tests PROPERTIES DISCOVERY_TIMEOUT 60)
if(SKYLUT_SANITIZE)
  # Mesa 22.3 leaks inside the Vulkan driver (see skylut_vulkan_tests in tests/CMakeLists.txt):
  # leak checks off for this suite only.
  skylut_stress_labels(skylut_stress_runtime_tests "stress;vulkan;opencl"
    "MESA_SHADER_CACHE_DISABLE=true;ASAN_OPTIONS=detect_leaks=0")
else()
  skylut_stress_labels(skylut_stress_runtime_tests "stress;vulkan;opencl" "MESA_SHADER_CACHE_DISABLE=true")
endif()

# The fuzz targets' corpus and regression inputs (fuzz/, docs/testing.md), replayed through the
# same LLVMFuzzerTestOneInput without libFuzzer, in every build: a crash the fuzzers found stays
# a failing test once its input is in fuzz/regressions/. Labels "unit;fuzz".
set(_fuzz ${PROJECT_SOURCE_DIR}/fuzz)
foreach(_target atmosphere_json exr_table)
  add_executable(skylut_fuzz_replay_${_target} ${_fuzz}/fuzz_${_target}.cpp ${_fuzz}/replay_main.cpp)
  target_link_libraries(skylut_fuzz_replay_${_target} PRIVATE skylut_runtime_cpp skylut_atmosphere
    skylut_compile_options)
  add_test(NAME fuzz.replay_${_target}
           COMMAND skylut_fuzz_replay_${_target} ${_fuzz}/corpus/${_target} ${_fuzz}/regressions/${_target})
  set_tests_properties(fuzz.replay_${_target} PROPERTIES LABELS "unit;fuzz")
endforeach()
# The tool that wrote fuzz/corpus/exr_table/ (not a test).
add_executable(skylut_make_exr_corpus make_exr_corpus.cpp)
target_link_libraries(skylut_make_exr_corpus PRIVATE skylut_runtime_cpp skylut_atmosphere
  skylut_compile_options)

# The table reader's regressions found by fuzzing, as named tests (labels "unit;fuzz").
add_executable(skylut_fuzz_regression_tests test_stress_exr_regressions.cpp)
target_link_libraries(skylut_fuzz_regression_tests PRIVATE skylut_runtime_cpp skylut_atmosphere
  skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_fuzz_regression_tests DISCOVERY_TIMEOUT 60)
skylut_stress_labels(skylut_fuzz_regression_tests "unit;fuzz")
