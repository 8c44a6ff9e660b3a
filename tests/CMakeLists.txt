find_package(GTest REQUIRED CONFIG)
# The tests read images back with OpenImageIO, a decoder independent of the writers (only the
# tests use it).
find_package(OpenImageIO 2.4 REQUIRED CONFIG)
include(GoogleTest)

# Labels: `unit` (fast, pure C++), `cli` (runs the skylut executable as a user would).
# Later suites add `opencl`, `vulkan` and `stress`; select with `ctest -L unit` etc.
add_executable(skylut_unit_tests
  test_atmosphere_json.cpp
  test_atmosphere_absorption.cpp
  test_shared_math.cpp
  test_mapping.cpp
  test_quadrature.cpp
  test_reference_closed_forms.cpp
  test_reference_properties.cpp
  test_multiple_scattering.cpp
  test_reference_absorption.cpp)
target_compile_definitions(skylut_unit_tests PRIVATE SKYLUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(skylut_unit_tests PRIVATE
  skylut_reference skylut_atmosphere skylut_shared_math skylut_compile_options
  GTest::gtest_main)
gtest_discover_tests(skylut_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The error statistics behind every accuracy figure (accuracy/), and skylut bench's reports of
# them on made-up results: pure C++, no device.
add_executable(skylut_accuracy_tests test_accuracy_statistics.cpp)
target_link_libraries(skylut_accuracy_tests PRIVATE skylut_accuracy skylut_bench skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(skylut_accuracy_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The shared math's table-lookup arithmetic and camera entry (lookup.glsl, camera_entry.glsl).
add_executable(skylut_shared_lookup_tests test_shared_lookup.cpp)
target_link_libraries(skylut_shared_lookup_tests PRIVATE skylut_shared_math skylut_lut_formats
  skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_shared_lookup_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The generator's embedded OpenCL program (no device needed): every shared-math file inlined.
add_executable(skylut_kernel_source_tests test_kernel_source.cpp)
target_include_directories(skylut_kernel_source_tests PRIVATE ${PROJECT_SOURCE_DIR}/generator/src)
target_compile_definitions(skylut_kernel_source_tests PRIVATE
  SKYLUT_SHARED_MATH_DIR="${PROJECT_SOURCE_DIR}/shared_math/skylut_math")
target_link_libraries(skylut_kernel_source_tests PRIVATE skylut_generator skylut_compile_options
  GTest::gtest_main)
gtest_discover_tests(skylut_kernel_source_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(skylut_cli_tests test_cli.cpp)
target_link_libraries(skylut_cli_tests PRIVATE skylut_atmosphere skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_tests PRIVATE
  SKYLUT_EXE="$<TARGET_FILE:skylut>"
  SKYLUT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(skylut_cli_tests skylut)
gtest_discover_tests(skylut_cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# Inputs beyond float32 arithmetic and reference threads that cannot start, refused through
# the executable (test_cli_float32_inputs.cpp): label cli.
add_executable(skylut_cli_float32_tests test_cli_float32_inputs.cpp)
target_link_libraries(skylut_cli_float32_tests PRIVATE skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_float32_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_float32_tests skylut)
gtest_discover_tests(skylut_cli_float32_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# A bake's warnings in the manifest and in `skylut info` (test_cli_bake_warnings.cpp): labels
# "cli;opencl"; the tests skip without an OpenCL device.
add_executable(skylut_cli_warnings_tests test_cli_bake_warnings.cpp)
target_link_libraries(skylut_cli_warnings_tests PRIVATE skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_warnings_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_warnings_tests skylut)
gtest_discover_tests(skylut_cli_warnings_tests PROPERTIES LABELS "cli;opencl" DISCOVERY_TIMEOUT 60)

# The header-only table reader (lut_formats/include/skylut/lut_formats/exr_table_reader.hpp) with OpenEXR
# alone: this program links nothing else; its test reads a missing file and must name it.
add_executable(skylut_exr_reader_only exr_reader_only.cpp)
target_include_directories(skylut_exr_reader_only PRIVATE ${PROJECT_SOURCE_DIR}/lut_formats/include)
target_link_libraries(skylut_exr_reader_only PRIVATE OpenEXR::OpenEXR)
add_test(NAME unit.exr_reader_needs_openexr_only
         COMMAND skylut_exr_reader_only ${CMAKE_CURRENT_BINARY_DIR}/no_such_table.exr)
set_tests_properties(unit.exr_reader_needs_openexr_only PROPERTIES LABELS unit WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "no_such_table.exr: not a readable OpenEXR table")
# The fuzzers' regression inputs through the header-only reader too: each is rejected by name
# before OpenEXR sizes a buffer from its header. 256 MiB: the reader of a valid 8 x 4 table
# peaks at a few MiB (ASan's shadow memory adds tens); without the check these took 1.9 GiB.
file(GLOB _exr_regressions ${PROJECT_SOURCE_DIR}/fuzz/regressions/exr_table/*.exr)
foreach(_input IN LISTS _exr_regressions)
  get_filename_component(_name ${_input} NAME_WE)
  add_test(NAME unit.exr_reader_rejects_${_name} COMMAND skylut_exr_reader_only ${_input} 256)
  set_tests_properties(unit.exr_reader_rejects_${_name} PROPERTIES LABELS "unit;fuzz"
    PASS_REGULAR_EXPRESSION "${_name}.exr: not a readable OpenEXR table"
    FAIL_REGULAR_EXPRESSION "limit exceeded")
endforeach()

# Scene profiles and the domain mappings (no device).
add_executable(skylut_profile_tests test_scene_profile.cpp)
target_link_libraries(skylut_profile_tests PRIVATE skylut_runtime_cpp skylut_atmosphere skylut_shared_math
  skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_profile_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Table files and baked directories (lut_formats/): OpenEXR I/O, hashes, manifest, check.
add_executable(skylut_lut_tests test_lut_file.cpp)
target_link_libraries(skylut_lut_tests PRIVATE skylut_runtime_cpp skylut_atmosphere
  OpenEXR::OpenEXR nlohmann_json::nlohmann_json skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_lut_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(skylut_sampler_tests test_cpu_sampler.cpp)
target_link_libraries(skylut_sampler_tests PRIVATE skylut_runtime_cpp skylut_generator skylut_shared_math
  skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_sampler_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(skylut_opencl_tests test_generator.cpp)
target_link_libraries(skylut_opencl_tests PRIVATE skylut_generator skylut_reference skylut_shared_math
  skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_opencl_tests PROPERTIES LABELS opencl DISCOVERY_TIMEOUT 60)

# The skylut executable's bake/devices/info/check/accuracy and eval --lut (test_cli_bake.cpp):
# tiny tables, so the suite stays fast; the tests that bake skip without an OpenCL device.
add_executable(skylut_cli_bake_tests test_cli_bake.cpp)
target_link_libraries(skylut_cli_bake_tests PRIVATE skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_bake_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_bake_tests skylut)
gtest_discover_tests(skylut_cli_bake_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
# bake --compression through the executable (test_cli_compression.cpp).
add_executable(skylut_cli_compression_tests test_cli_compression.cpp)
target_link_libraries(skylut_cli_compression_tests PRIVATE skylut_compile_options skylut_lut_formats GTest::gtest_main)
target_compile_definitions(skylut_cli_compression_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_compression_tests skylut)
gtest_discover_tests(skylut_cli_compression_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
# Labels "cli;opencl": gtest_discover_tests splits a list-valued property (CMake 3.25), so the
# labels are set by a CTest include file that runs after the discovered tests are added
# (GoogleTest's discovery leaves their names in skylut_cli_bake_tests_TESTS).
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bake_tests_labels.cmake"
  "if(skylut_cli_bake_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_cli_bake_tests_TESTS} PROPERTIES LABELS \"cli;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bake_tests_labels.cmake")
# bake --verify / --max-error / --error-budget (test_cli_bake_verify.cpp, test_cli_bake_budget.cpp). Labels "cli;opencl", set like the above.
add_executable(skylut_cli_bake_verify_tests test_cli_bake_verify.cpp test_cli_bake_budget.cpp)
target_link_libraries(skylut_cli_bake_verify_tests PRIVATE skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_bake_verify_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_bake_verify_tests skylut)
gtest_discover_tests(skylut_cli_bake_verify_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bake_verify_tests_labels.cmake"
  "if(skylut_cli_bake_verify_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_cli_bake_verify_tests_TESTS} PROPERTIES LABELS \"cli;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bake_verify_tests_labels.cmake")
# A bake never loses a table (test_cli_bake_atomic.cpp): faults injected at every write step,
# the lock, sizes and memory refused before work. Labels "cli;opencl", set like the above.
add_executable(skylut_cli_bake_atomic_tests test_cli_bake_atomic.cpp)
target_link_libraries(skylut_cli_bake_atomic_tests PRIVATE skylut_compile_options GTest::gtest_main)
target_compile_definitions(skylut_cli_bake_atomic_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_bake_atomic_tests skylut)
gtest_discover_tests(skylut_cli_bake_atomic_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bake_atomic_tests_labels.cmake"
  "if(skylut_cli_bake_atomic_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_cli_bake_atomic_tests_TESTS} PROPERTIES LABELS \"cli;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bake_atomic_tests_labels.cmake")

# The shared math compiles as GLSL 330, ES 300 and Vulkan 450 (label `glsl`; skipped where
# glslangValidator is missing).
add_test(NAME glsl.shared_math_compiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/glsl/compile_shared_math.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(glsl.shared_math_compiles PROPERTIES LABELS glsl SKIP_RETURN_CODE 77)

# The GLSL runtime compiles in every dialect, flattened and through #include, with and without
# SKYLUT_MANUAL_FILTERING, without a diagnostic; its global names are prefixed (label `glsl`).
add_test(NAME glsl.runtime_compiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/glsl/compile_runtime.sh ${PROJECT_SOURCE_DIR} ${SKYLUT_GLSL_DIR})
set_tests_properties(glsl.runtime_compiles PROPERTIES LABELS glsl SKIP_RETURN_CODE 77)

# Headless Vulkan compute (vulkan/): glslang compile, buffers, bilinear/trilinear sampling,
# timestamps (label `vulkan`; skipped where no Vulkan device exists). The shader cache is off
# so every run compiles what it tests.
add_executable(skylut_vulkan_tests test_vulkan_compute.cpp)
target_link_libraries(skylut_vulkan_tests PRIVATE skylut_vulkan skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_vulkan_tests PROPERTIES LABELS vulkan
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
if(SKYLUT_SANITIZE)
  # Mesa 22.3's Vulkan stack leaks 128 bytes per instance inside the driver, which is unloaded
  # by exit so no LSan suppression can name it: leak checks off for this suite only. (A second
  # ENVIRONMENT entry cannot go through gtest_discover_tests, which splits lists.)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_vulkan_tests_env.cmake"
    "if(skylut_vulkan_tests_TESTS)\n"
    "  set_tests_properties(\${skylut_vulkan_tests_TESTS} PROPERTIES ENVIRONMENT\n"
    "    \"MESA_SHADER_CACHE_DISABLE=true;ASAN_OPTIONS=detect_leaks=0\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
    "${CMAKE_CURRENT_BINARY_DIR}/skylut_vulkan_tests_env.cmake")
endif()

# The GLSL runtime on Vulkan against the CPU sampler and the reference (labels `vulkan` and
# `opencl`: it bakes the default tables in-process; skipped where either device is missing).
add_executable(skylut_runtime_vulkan_tests test_runtime_vulkan.cpp)
target_link_libraries(skylut_runtime_vulkan_tests PRIVATE skylut_render skylut_generator skylut_reference
  skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_runtime_vulkan_tests PROPERTIES
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_runtime_vulkan_tests_labels.cmake"
  "if(skylut_runtime_vulkan_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_runtime_vulkan_tests_TESTS} PROPERTIES LABELS \"vulkan;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_runtime_vulkan_tests_labels.cmake")

# The sky-view stages (runtime_glsl/skylut_skyview.glsl) against the per-pixel tables and the
# reference (labels "vulkan;opencl"; skip without either device).
add_executable(skylut_skyview_vulkan_tests test_skyview_vulkan.cpp)
target_link_libraries(skylut_skyview_vulkan_tests PRIVATE skylut_render skylut_generator skylut_reference
  skylut_accuracy skylut_runtime_cpp skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_skyview_vulkan_tests PROPERTIES
  TEST_LIST skylut_skyview_vulkan_tests_TESTS ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_skyview_vulkan_tests_labels.cmake"
  "if(skylut_skyview_vulkan_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_skyview_vulkan_tests_TESTS} PROPERTIES LABELS \"vulkan;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_skyview_vulkan_tests_labels.cmake")

# The aerial-perspective volume (runtime_glsl/skylut_aerial.glsl) against the reference and the
# tables' aerial perspective; its mapping pairs on the CPU (labels "vulkan;opencl"; the device
# tests skip without either device).
add_executable(skylut_aerial_vulkan_tests test_aerial_vulkan.cpp)
target_link_libraries(skylut_aerial_vulkan_tests PRIVATE skylut_render skylut_generator skylut_reference
  skylut_accuracy skylut_runtime_cpp skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_aerial_vulkan_tests PROPERTIES
  TEST_LIST skylut_aerial_vulkan_tests_TESTS ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_aerial_vulkan_tests_labels.cmake"
  "if(skylut_aerial_vulkan_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_aerial_vulkan_tests_TESTS} PROPERTIES LABELS \"vulkan;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_aerial_vulkan_tests_labels.cmake")

# `skylut render --method skyview` and `skylut bench --frames --quick` as users run them
# (test_cli_skyview.cpp): labels "cli;vulkan;opencl"; the tests skip without a device.
add_executable(skylut_cli_skyview_tests test_cli_skyview.cpp)
target_link_libraries(skylut_cli_skyview_tests PRIVATE skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_skyview_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_skyview_tests skylut)
gtest_discover_tests(skylut_cli_skyview_tests PROPERTIES
  TEST_LIST skylut_cli_skyview_tests_TESTS ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_skyview_tests_labels.cmake"
  "if(skylut_cli_skyview_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_cli_skyview_tests_TESTS} PROPERTIES LABELS \"cli;vulkan;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_skyview_tests_labels.cmake")

# The built-in scene profiles baked, validated, sampled on the CPU and on Vulkan (labels
# "opencl;vulkan"; each part skips without its device).
add_executable(skylut_profile_bake_tests test_profiles_bake.cpp)
target_link_libraries(skylut_profile_bake_tests PRIVATE skylut_render skylut_generator skylut_reference
  OpenEXR::OpenEXR skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_profile_bake_tests PROPERTIES
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_profile_bake_tests_labels.cmake"
  "if(skylut_profile_bake_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_profile_bake_tests_TESTS} PROPERTIES LABELS \"opencl;vulkan\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_profile_bake_tests_labels.cmake")

# `skylut render` as users run it (test_cli_render.cpp): tiny images and tables; the tests
# that render skip where `skylut render` reports no Vulkan device (those that need tables also
# without OpenCL). Labels "cli;vulkan", set like skylut_cli_bake_tests' above.
# The images are read back with OpenImageIO, a decoder independent of the writers. Debian 12's
# OpenImageIO config lists /usr/include/opencv4 among its include directories without
# depending on libopencv-dev, and CMake refuses a missing include path: drop it when absent.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs AND NOT EXISTS /usr/include/opencv4)
    list(FILTER _dirs EXCLUDE REGEX "/opencv4$")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_dirs}")
  endif()
endforeach()
add_executable(skylut_cli_render_tests test_cli_render.cpp)
target_link_libraries(skylut_cli_render_tests PRIVATE skylut_compile_options
  nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO GTest::gtest_main)
target_compile_definitions(skylut_cli_render_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_render_tests skylut)
gtest_discover_tests(skylut_cli_render_tests PROPERTIES
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_render_tests_labels.cmake"
  "if(skylut_cli_render_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_cli_render_tests_TESTS} PROPERTIES LABELS \"cli;vulkan\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_render_tests_labels.cmake")

# Stress suite and fuzz-corpus replay (tests/stress/, docs/testing.md): label `stress`.
add_subdirectory(stress)
add_subdirectory(viewer)  # `skylut view` (tests/viewer/): labels viewer, unit, gl

# The installed package as an engine gets it (tests/consumer/run_consumer_test.sh): install
# into a temporary prefix, move it, check the package's components and pkg-config file, build
# examples/consumer against it and compare its image with `skylut render`'s. Labels
# install;vulkan, and opencl: it bakes its tables. Skipped (77) without either device.
add_executable(skylut_compare_exr consumer/compare_exr.cpp)
target_link_libraries(skylut_compare_exr PRIVATE OpenEXR::OpenEXR skylut_compile_options)
add_test(NAME install.consumer_matches_render
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:skylut_compare_exr> ${PROJECT_VERSION} ${CMAKE_CXX_COMPILER})
set(_consumer_env "MESA_SHADER_CACHE_DISABLE=true")
if(SKYLUT_SANITIZE)
  # A sanitizer build installs instrumented archives: what links them (the consumer, the
  # pkg-config reader) links the sanitizer runtimes too; Mesa's driver leak (skylut_vulkan_tests
  # above) turns leak checks off.
  list(APPEND _consumer_env "SKYLUT_CONSUMER_FLAGS=-fsanitize=address,undefined" "ASAN_OPTIONS=detect_leaks=0")
endif()
set_tests_properties(install.consumer_matches_render PROPERTIES LABELS "install;vulkan;opencl"
  SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "${_consumer_env}")

# `skylut bench` as users run it (test_cli_bench.cpp): --help, --list, rejected options, and
# one small run over the full 10,000-geometry set that skips where `skylut bench` reports no
# Vulkan or OpenCL device; plus the sweep's analysis and reports on made-up results (linked
# from skylut_bench, no device). Labels "cli;vulkan;opencl", set like the suites above.
add_executable(skylut_cli_bench_tests test_cli_bench.cpp)
target_link_libraries(skylut_cli_bench_tests PRIVATE skylut_bench skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_bench_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_bench_tests skylut)
gtest_discover_tests(skylut_cli_bench_tests PROPERTIES
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bench_tests_labels.cmake"
  "if(skylut_cli_bench_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_cli_bench_tests_TESTS} PROPERTIES LABELS \"cli;vulkan;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_bench_tests_labels.cmake")

# The docs against the code's table versions and against references a reader cannot follow
# (scripts/check_docs.sh), and the check's own behaviour on made-up repositories.
add_test(NAME docs.check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_docs.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.check PROPERTIES LABELS unit)
add_test(NAME docs.check_selftest COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docs_check_selftest.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.check_selftest PROPERTIES LABELS unit)

# The command line's helpers (suggestions, progress, size and range text) without the
# executable: label unit.
add_executable(skylut_cli_helper_tests test_cli_helpers.cpp)
target_link_libraries(skylut_cli_helper_tests PRIVATE skylut_cli skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_cli_helper_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The ray-march's step bound (test_raymarch_limits.cpp): Mesa's loop counter measured on the
# device, the GLSL ray-march at the bound against the reference, and `skylut render --steps` /
# `skylut bench --configs` refusing what lies beyond. Labels "cli;vulkan"; the device tests
# skip without Vulkan.
add_executable(skylut_raymarch_limits_tests test_raymarch_limits.cpp)
target_link_libraries(skylut_raymarch_limits_tests PRIVATE skylut_render skylut_reference skylut_compile_options
  GTest::gtest_main)
target_compile_definitions(skylut_raymarch_limits_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_raymarch_limits_tests skylut)
gtest_discover_tests(skylut_raymarch_limits_tests PROPERTIES
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_raymarch_limits_tests_labels.cmake"
  "if(skylut_raymarch_limits_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_raymarch_limits_tests_TESTS} PROPERTIES LABELS \"cli;vulkan\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_raymarch_limits_tests_labels.cmake")

# The sun disc against a GPU whose cos and sin are only as precise as GLSL requires (label
# `vulkan`; skipped where no Vulkan device exists).
add_executable(skylut_sun_disc_tests test_sun_disc_precision.cpp)
add_dependencies(skylut_sun_disc_tests skylut_glsl)
target_compile_definitions(skylut_sun_disc_tests PRIVATE SKYLUT_TEST_GLSL450="${SKYLUT_GLSL_FLAT_450}")
target_link_libraries(skylut_sun_disc_tests PRIVATE skylut_runtime_cpp skylut_vulkan skylut_atmosphere
  skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_sun_disc_tests PROPERTIES LABELS vulkan
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)

# The parameter block in the manifest and `skylut info --params` (test_params_export.cpp):
# labels "cli;opencl"; the tests that bake skip without an OpenCL device.
add_executable(skylut_params_export_tests test_params_export.cpp)
target_link_libraries(skylut_params_export_tests PRIVATE skylut_runtime_cpp skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_params_export_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>"
  SKYLUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(skylut_params_export_tests skylut)
gtest_discover_tests(skylut_params_export_tests PROPERTIES DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_params_export_tests_labels.cmake"
  "if(skylut_params_export_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_params_export_tests_TESTS} PROPERTIES LABELS \"cli;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_params_export_tests_labels.cmake")

# The baked files read as an integrator would, with PyPI's OpenEXR under three.js EXRLoader's
# rules (tests/exr_loaders/): labels "cli;opencl"; skipped without an OpenCL device or without
# the module (python3 -m venv build/pyenv && build/pyenv/bin/pip install OpenEXR numpy).
if(NOT SKYLUT_TEST_PYTHON)
  if(EXISTS ${CMAKE_BINARY_DIR}/pyenv/bin/python3)
    set(_skylut_test_python ${CMAKE_BINARY_DIR}/pyenv/bin/python3)
  else()
    find_package(Python3 REQUIRED COMPONENTS Interpreter)  # found in generator/, not in this scope
    set(_skylut_test_python ${Python3_EXECUTABLE})
  endif()
  set(SKYLUT_TEST_PYTHON ${_skylut_test_python} CACHE FILEPATH
    "Python with the PyPI OpenEXR module, for the plain-channel reading test" FORCE)
endif()
add_test(NAME cli.exr_plain_channels_python_openexr
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exr_loaders/run_check.sh $<TARGET_FILE:skylut>
                 ${SKYLUT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/exr_loaders)
set_tests_properties(cli.exr_plain_channels_python_openexr PROPERTIES LABELS "cli;opencl" SKIP_RETURN_CODE 77)

# skylut export (test_cli_export.cpp): raw and exr-rgb against the engine-table loader; labels
# "cli;opencl" (the tests bake; they skip without an OpenCL device).
add_executable(skylut_cli_export_tests test_cli_export.cpp)
target_link_libraries(skylut_cli_export_tests PRIVATE skylut_runtime_cpp skylut_compile_options
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(skylut_cli_export_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_cli_export_tests skylut)
gtest_discover_tests(skylut_cli_export_tests PROPERTIES DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_export_tests_labels.cmake"
  "if(skylut_cli_export_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_cli_export_tests_TESTS} PROPERTIES LABELS \"cli;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_cli_export_tests_labels.cmake")

# The WebGL2 example (examples/webgl/) in headless Debian chromium (SwiftShader) against
# `skylut render` of the same view, sun disc included (tests/web/webgl_matches_render.py):
# label "web;vulkan;opencl"; skipped with a message without chromium, an OpenCL or Vulkan
# device, or the PyPI OpenEXR module. Leaves webgl_screenshot.png in build/tests/.
add_test(NAME web.webgl_matches_render
         COMMAND ${SKYLUT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/web/webgl_matches_render.py
                 $<TARGET_FILE:skylut> ${SKYLUT_GLSL_DIR}/skylut_glsl300es.glsl ${PROJECT_SOURCE_DIR}/examples/webgl)
set_tests_properties(web.webgl_matches_render PROPERTIES LABELS "web;vulkan;opencl" SKIP_RETURN_CODE 77 TIMEOUT 600)
# The same with float16 textures (skylut export --half): what half floats cost, within the
# bound the script derives (labels as above).
add_test(NAME web.webgl_half_textures
         COMMAND ${SKYLUT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/web/webgl_matches_render.py
                 $<TARGET_FILE:skylut> ${SKYLUT_GLSL_DIR}/skylut_glsl300es.glsl ${PROJECT_SOURCE_DIR}/examples/webgl --half)
set_tests_properties(web.webgl_half_textures PROPERTIES LABELS "web;vulkan;opencl" SKIP_RETURN_CODE 77 TIMEOUT 600)
# And the fallback without OES_texture_float_linear: NEAREST textures, SKYLUT_MANUAL_FILTERING.
add_test(NAME web.webgl_manual_filtering
         COMMAND ${SKYLUT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/web/webgl_matches_render.py
                 $<TARGET_FILE:skylut> ${SKYLUT_GLSL_DIR}/skylut_glsl300es.glsl ${PROJECT_SOURCE_DIR}/examples/webgl --manual)
set_tests_properties(web.webgl_manual_filtering PROPERTIES LABELS "web;vulkan;opencl" SKIP_RETURN_CODE 77 TIMEOUT 600)

# The absorbing layer (ozone) in the OpenCL tables and the GLSL ray-march against the reference
# (labels `opencl` and `vulkan`; skipped where a device is missing).
add_executable(skylut_absorption_runtime_tests test_absorption_runtime.cpp)
target_link_libraries(skylut_absorption_runtime_tests PRIVATE skylut_render skylut_generator skylut_reference
  skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_absorption_runtime_tests PROPERTIES
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" DISCOVERY_TIMEOUT 60)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_absorption_runtime_tests_labels.cmake"
  "if(skylut_absorption_runtime_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_absorption_runtime_tests_TESTS} PROPERTIES LABELS \"vulkan;opencl\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_absorption_runtime_tests_labels.cmake")

# The multiple-scattering approximation of Hillaire 2020 in the OpenCL bake against the Monte
# Carlo reference (label `opencl`; skipped without a device).
add_executable(skylut_multiple_scattering_bake_tests test_multiple_scattering_bake.cpp)
target_link_libraries(skylut_multiple_scattering_bake_tests PRIVATE skylut_bench skylut_generator skylut_reference skylut_shared_math
  skylut_runtime_cpp skylut_lut_formats skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_multiple_scattering_bake_tests PROPERTIES LABELS opencl DISCOVERY_TIMEOUT 60)

# The twilight march (test_twilight_march.cpp): its weight and rule, and the default tables
# against the reference on the twilight focus (label `opencl`; the bake skips without a device).
add_executable(skylut_twilight_march_tests test_twilight_march.cpp)
target_link_libraries(skylut_twilight_march_tests PRIVATE skylut_generator skylut_reference skylut_accuracy
  skylut_runtime_cpp skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_twilight_march_tests PROPERTIES LABELS opencl DISCOVERY_TIMEOUT 60)

# Sky irradiance (test_sky_irradiance.cpp): the hemisphere quadrature's closed forms, and the CPU
# sampler on the default tables against the reference (label `opencl`; the bake skips without a
# device).
add_executable(skylut_sky_irradiance_tests test_sky_irradiance.cpp)
target_link_libraries(skylut_sky_irradiance_tests PRIVATE skylut_generator skylut_reference
  skylut_runtime_cpp skylut_shared_math skylut_compile_options GTest::gtest_main)
gtest_discover_tests(skylut_sky_irradiance_tests PROPERTIES LABELS opencl DISCOVERY_TIMEOUT 60)
