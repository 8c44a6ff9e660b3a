# The GLSL runtime on Vulkan: view-ray queries (GpuSky) behind `skylut render`, the lavapipe
# validation and the GPU cost benchmarks. The shader source is embedded: the build's
# flattened 450 runtime file + shaders/sky_queries.comp, compiled with glslang at run time.
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/embedded_render_shaders.cpp)
skylut_embed_files(OUT ${_gen} HEADER render_shaders.hpp NAMESPACE skylut::render::detail
                   FUNCTION embedded_render_shaders KEY name
                   FILES ${SKYLUT_GLSL_FLAT_450} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky_queries.comp
                         ${CMAKE_CURRENT_SOURCE_DIR}/shaders/skyview_build.comp
                         ${CMAKE_CURRENT_SOURCE_DIR}/shaders/aerial_build.comp)
# zlib for the PNG encoder (image_output.cpp); OpenEXR is the project's EXR library.
find_package(ZLIB REQUIRED)

add_library(skylut_render
  src/gpu_sky.cpp
  src/camera_rays.cpp
  src/render_sky.cpp
  src/image_output.cpp
  ${_gen})
add_dependencies(skylut_render skylut_glsl)
target_include_directories(skylut_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(skylut_render
  PUBLIC skylut_runtime_cpp skylut_vulkan skylut_reference skylut_accuracy
  PRIVATE skylut_shared_math OpenEXR::OpenEXR ZLIB::ZLIB skylut_version $<BUILD_INTERFACE:skylut_compile_options>)
# The package (cmake/SkylutInstall.cmake): skylut::render, headers into include/skylut/.
skylut_install_library(skylut_render NAME render SET render HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
