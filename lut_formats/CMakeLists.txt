# Reading, writing and validating skylut table files (docs/lut_format.md) and the manifest of a
# baked directory. OpenEXR + OpenSSL (SHA-256) only: no OpenCL, OIIO or GPU code.
add_library(skylut_lut_formats
  src/table_metadata.cpp
  src/exr_table_io.cpp
  src/content_hash.cpp
  src/atomic_write.cpp
  src/manifest.cpp
  src/check_directory.cpp
  src/describe.cpp
  src/engine_tables.cpp
  src/scene_profile.cpp)
# The CPU sampler (lut_formats/src/cpu_sampler.cpp) is written separately; it joins this
# library as soon as it exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/cpu_sampler.cpp)
  target_sources(skylut_lut_formats PRIVATE src/cpu_sampler.cpp)
  target_link_libraries(skylut_lut_formats PRIVATE skylut_shared_math)
endif()
target_include_directories(skylut_lut_formats PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_link_libraries(skylut_lut_formats
  PUBLIC skylut_atmosphere OpenEXR::OpenEXR nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto $<BUILD_INTERFACE:skylut_compile_options>)
# The package (cmake/SkylutInstall.cmake): skylut::lut_formats, headers into include/skylut/.
skylut_install_library(skylut_lut_formats NAME lut_formats SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
