# An engine-side consumer of an installed skylut (docs/integrating.md): it lives outside the
# skylut tree and finds the package from an install prefix,
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
# loads a baked directory, uploads the tables, compiles its own compute shader against the
# installed GLSL runtime and writes one sky image (linear EXR) headless on Vulkan.
cmake_minimum_required(VERSION 3.25)
project(skylut_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# runtime_cpp: the tables and the parameter block (OpenEXR, no GPU code); vulkan: headless
# Vulkan compute with glslang. Asking for exactly these means the generator's OpenCL is never
# looked for.
find_package(skylut 0.1 CONFIG REQUIRED COMPONENTS runtime_cpp vulkan version)
# The image writer uses OpenEXR directly (skylut's config has already found it for
# runtime_cpp; asking again states the consumer's own dependency).
find_package(OpenEXR 3.1 CONFIG REQUIRED)

add_executable(skylut_consumer
  src/main.cpp
  src/options.cpp
  src/camera.cpp
  src/sky_pass.cpp
  src/exr_image.cpp)
target_link_libraries(skylut_consumer PRIVATE
  skylut::runtime_cpp skylut::vulkan skylut::version OpenEXR::OpenEXR)
# Where the shaders are found at run time (both overridable on the command line): the installed
# GLSL runtime, found through the package, and this example's own shader.
target_compile_definitions(skylut_consumer PRIVATE
  SKYLUT_CONSUMER_GLSL_DIR="${skylut_GLSL_DIR}"
  SKYLUT_CONSUMER_SHADER="${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky.comp"
  SKYLUT_CONSUMER_PACKAGE_VERSION="${skylut_VERSION}")
target_compile_options(skylut_consumer PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
