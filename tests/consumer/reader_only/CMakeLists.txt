# Configure-only check of skylutConfig.cmake's components (run_consumer_test.sh): the format
# reader alone must not even look for OpenCL, Vulkan or glslang; with those missing (as
# on an engine's machine without them) the other components must be reported missing, not
# break the configure; a version the package is not compatible with must not be accepted.
cmake_minimum_required(VERSION 3.25)
project(skylut_reader_only LANGUAGES CXX)

function(expect condition message)
  if(NOT ${condition})
    message(FATAL_ERROR "reader_only: expected ${message}")
  endif()
endfunction()

find_package(skylut 0.1 CONFIG REQUIRED COMPONENTS lut_formats)
expect(skylut_lut_formats_FOUND "skylut_lut_formats_FOUND")
foreach(_t skylut::lut_formats skylut::atmosphere skylut::version)
  if(NOT TARGET ${_t})
    message(FATAL_ERROR "reader_only: expected the target ${_t}")
  endif()
endforeach()
foreach(_t skylut::generator skylut::vulkan skylut::render)
  if(TARGET ${_t})
    message(FATAL_ERROR "reader_only: ${_t} was loaded for a lut_formats-only consumer")
  endif()
endforeach()
foreach(_p OpenCL Vulkan glslang)
  if(DEFINED ${_p}_FOUND)
    message(FATAL_ERROR "reader_only: ${_p} was looked for by a lut_formats-only consumer")
  endif()
endforeach()
if(NOT EXISTS "${skylut_GLSL_DIR}/skylut.glsl" OR NOT EXISTS "${skylut_GLSL_DIR}/skylut_glsl330.glsl")
  message(FATAL_ERROR "reader_only: skylut_GLSL_DIR (${skylut_GLSL_DIR}) lacks the GLSL runtime")
endif()
expect(skylut_TABLE_SCHEMA_VERSION "skylut_TABLE_SCHEMA_VERSION to be set")

# From here on, as on a machine without them.
foreach(_p OpenCL Vulkan glslang)
  set(CMAKE_DISABLE_FIND_PACKAGE_${_p} TRUE)
endforeach()

# No COMPONENTS: whatever can be loaded is; the rest is left out quietly.
find_package(skylut 0.1 CONFIG)
expect(skylut_FOUND "find_package(skylut) without components to succeed without OpenCL/Vulkan")
if(skylut_generator_FOUND OR skylut_vulkan_FOUND)
  message(FATAL_ERROR "reader_only: components reported found without their dependencies")
endif()

# Incompatible versions are refused (0.y: same minor only, docs/public_surface.md).
find_package(skylut 99 CONFIG QUIET)
if(skylut_FOUND)
  message(FATAL_ERROR "reader_only: find_package(skylut 99) accepted version ${skylut_VERSION}")
endif()

# Asking for a component whose dependencies are missing fails, naming them.
find_package(skylut 0.1 CONFIG QUIET COMPONENTS vulkan)
if(skylut_FOUND OR NOT skylut_NOT_FOUND_MESSAGE MATCHES "Vulkan")
  message(FATAL_ERROR "reader_only: COMPONENTS vulkan without Vulkan: FOUND=${skylut_FOUND}, "
                      "message '${skylut_NOT_FOUND_MESSAGE}'")
endif()
message(STATUS "reader_only: components behave")
