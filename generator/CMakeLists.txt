# The OpenCL table generator (docs/lut_format.md): kernels built at run time from embedded
# source, host code in src/. The program is generator/kernels/bake.cl with its #includes (the
# OpenCL prelude, the shared math) inlined at build time by the script that flattens the GLSL
# runtime, so a new shared-math file needs only its #include in skylut_math.glsl.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB SKYLUT_KERNEL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.cl
  ${PROJECT_SOURCE_DIR}/shared_math/skylut_math/*.glsl)
set(_program ${CMAKE_CURRENT_BINARY_DIR}/skylut_kernels.cl)
add_custom_command(
  OUTPUT ${_program}
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/runtime_glsl/flatten_glsl.py
          --entry ${CMAKE_CURRENT_SOURCE_DIR}/kernels/bake.cl
          --include-dir ${CMAKE_CURRENT_SOURCE_DIR}/kernels --include-dir ${PROJECT_SOURCE_DIR}/shared_math
          --dialect opencl --version ${PROJECT_VERSION} --out ${_program}
  DEPENDS ${PROJECT_SOURCE_DIR}/runtime_glsl/flatten_glsl.py ${SKYLUT_KERNEL_SOURCES}
  COMMENT "Flattening the OpenCL program"
  VERBATIM)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/embedded_kernels.cpp)
skylut_embed_files(OUT ${_gen} HEADER kernel_source.hpp NAMESPACE skylut::generator::detail
                   FUNCTION embedded_kernel_files KEY name FILES ${_program})

add_library(skylut_generator
  src/gauss_legendre.cpp
  src/apply_profile.cpp
  src/kernel_source.cpp
  src/opencl_generator.cpp
  src/multiple_orders.cpp
  src/bake_directory.cpp
  src/error_budget.cpp
  src/verify_baked.cpp
  src/export_directory.cpp
  src/bake_lock.cpp
  src/bake_memory.cpp
  src/directory_commit.cpp
  src/fault_injection.cpp
  ${_gen})
target_include_directories(skylut_generator PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_compile_definitions(skylut_generator PRIVATE
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS)
target_link_libraries(skylut_generator
  PUBLIC skylut_atmosphere skylut_lut_formats skylut_scene_profiles
  PRIVATE skylut_shared_math skylut_version skylut_accuracy skylut_runtime_cpp OpenCL::OpenCL $<BUILD_INTERFACE:skylut_compile_options>)
# The C++ bindings header trips -Wconversion/-Wshadow; it is a system header here.
target_compile_options(skylut_generator PRIVATE -Wno-ignored-attributes)
# The package (cmake/SkylutInstall.cmake): skylut::generator, headers into include/skylut/.
skylut_install_library(skylut_generator NAME generator SET generator HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
