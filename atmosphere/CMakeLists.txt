# Atmosphere description: the public JSON format (docs/atmosphere_format.md), its
# validation, and the embedded presets.
set(SKYLUT_PRESET_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/presets/earth.json
  ${CMAKE_CURRENT_SOURCE_DIR}/presets/earth-single.json
  ${CMAKE_CURRENT_SOURCE_DIR}/presets/mars.json
  ${CMAKE_CURRENT_SOURCE_DIR}/presets/seed.json)

# Embed the preset files verbatim (one source of truth: the .json files in presets/).
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp)
skylut_embed_files(OUT ${_gen} HEADER embedded_presets.hpp NAMESPACE skylut::atmosphere::detail
                   FUNCTION embedded_presets KEY stem FILES ${SKYLUT_PRESET_FILES})

add_library(skylut_atmosphere
  src/atmosphere_json.cpp
  src/json_document.cpp
  src/validate.cpp
  src/presets.cpp
  ${_gen})
target_include_directories(skylut_atmosphere PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_link_libraries(skylut_atmosphere
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:skylut_compile_options>)
# The package (cmake/SkylutInstall.cmake): skylut::atmosphere, headers into include/skylut/.
skylut_install_library(skylut_atmosphere NAME atmosphere SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
