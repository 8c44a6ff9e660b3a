# Headless Vulkan compute (vulkan/README.md): GLSL -> SPIR-V with the glslang library and
# dispatches over sampled RGBA32F textures and buffers. Validates runtime_glsl/ on Vulkan
# (lavapipe where there is no GPU) and backs `skylut render`.
add_library(skylut_vulkan
  src/vk_check.cpp
  src/include_resolver.cpp
  src/glsl_compiler.cpp
  src/vulkan_context.cpp
  src/gpu_memory.cpp
  src/command_submit.cpp
  src/texture_upload.cpp
  src/compute_run.cpp)
target_include_directories(skylut_vulkan PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
# glslang is static (Debian's glslang-dev); glslang::SPIRV pulls in glslang and SPIRV-Tools.
# Its headers and Vulkan's live in /usr/include, a system directory, so they do not trip
# -Wconversion/-Wshadow.
target_link_libraries(skylut_vulkan
  PRIVATE skylut_accuracy Vulkan::Vulkan glslang::SPIRV glslang::glslang glslang::glslang-default-resource-limits
          $<BUILD_INTERFACE:skylut_compile_options>)
# glslang is built without RTTI: UBSan's vptr check (SKYLUT_SANITIZE) would need the typeinfo
# of glslang::TShader/TProgram, which the library does not have.
set_source_files_properties(src/glsl_compiler.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
# The package (cmake/SkylutInstall.cmake): skylut::vulkan, headers into include/skylut/.
skylut_install_library(skylut_vulkan NAME vulkan SET vulkan HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
