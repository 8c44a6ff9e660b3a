# The C++ side of the runtime: the engine-table loader (textures in the layout the GLSL runtime
# samples, and its parameter block) and the CPU sampler (what the GLSL runtime computes, in
# float32 on the CPU: `skylut eval --lut`, `skylut accuracy`). No OpenCL or GPU code.
add_library(skylut_runtime_cpp src/engine_tables.cpp src/cpu_sampler.cpp src/sky_irradiance.cpp src/skyview.cpp src/aerial.cpp src/params_export.cpp)
target_include_directories(skylut_runtime_cpp PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(skylut_runtime_cpp
  PUBLIC skylut_atmosphere skylut_lut_formats skylut_scene_profiles
  PRIVATE skylut_shared_math $<BUILD_INTERFACE:skylut_compile_options>)
skylut_install_library(skylut_runtime_cpp NAME runtime_cpp SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
