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
  src/texel_geometry.cpp
  src/scattering_parts.cpp
  src/write_table_files.cpp)
target_include_directories(skylut_lut_formats PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_link_libraries(skylut_lut_formats
  PUBLIC skylut_atmosphere OpenEXR::OpenEXR nlohmann_json::nlohmann_json
  PRIVATE skylut_shared_math OpenSSL::Crypto $<BUILD_INTERFACE:skylut_compile_options>)
# The package (cmake/SkylutInstall.cmake): skylut::lut_formats, headers into include/skylut/.
skylut_install_library(skylut_lut_formats NAME lut_formats SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
