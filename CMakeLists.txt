cmake_minimum_required(VERSION 3.25)
project(skylut VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Precomputed-sky lookup-table generator and GLSL runtime")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SKYLUT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SKYLUT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SKYLUT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SKYLUT_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; docs/testing.md)" OFF)
option(SKYLUT_BUILD_VIEWER "Build `skylut view` (GLFW, Dear ImGui, OpenGL 3.3; off with a message if missing)" ON)

# Every dependency comes from a Debian 12 package (scripts/install_deps.sh lists them); each
# one found here is linked by some library below.
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(OpenEXR 3.1 REQUIRED CONFIG)
find_package(OpenSSL REQUIRED)
find_package(OpenCL 1.2 REQUIRED)
find_package(glslang REQUIRED CONFIG)
find_package(Vulkan REQUIRED)

# Numerical code must keep IEEE semantics: no fast-math anywhere (NaN checks, denormals and
# reproducibility depend on it). -ffp-contract=off keeps the double reference bit-stable
# across compilers that would otherwise fuse multiply-adds differently.
add_library(skylut_compile_options INTERFACE)
target_compile_options(skylut_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -fno-fast-math -ffp-contract=off)
if(SKYLUT_SANITIZE)
  target_compile_options(skylut_compile_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(skylut_compile_options INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/SkylutEmbed.cmake)
include(cmake/SkylutInstall.cmake)  # skylut_install_library()

# skylut/version.hpp (kVersion), for every library that stamps its version into outputs.
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/skylut/version.hpp @ONLY)
add_library(skylut_version INTERFACE)
target_include_directories(skylut_version INTERFACE $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
skylut_install_library(skylut_version NAME version SET core HEADERS ${CMAKE_BINARY_DIR}/generated)

# Libraries, lowest first (docs/README.md "Layout"), then the tools built on them.
add_subdirectory(shared_math)
add_subdirectory(runtime_glsl)
add_subdirectory(atmosphere)
add_subdirectory(reference)
add_subdirectory(accuracy)
add_subdirectory(lut_formats)
add_subdirectory(scene_profiles)
add_subdirectory(runtime_cpp)
add_subdirectory(generator)
add_subdirectory(vulkan)
add_subdirectory(render)
add_subdirectory(bench)
if(SKYLUT_BUILD_VIEWER)
  add_subdirectory(tools/viewer)  # before tools/cli, which links skylut_viewer when it exists
endif()
add_subdirectory(tools/cli)
# After every library: the export sets, package config, pkg-config file and docs.
include(cmake/SkylutPackage.cmake)

if(SKYLUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SKYLUT_BUILD_BENCHMARKS)
  add_subdirectory(tools/microbench)
endif()
if(SKYLUT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
