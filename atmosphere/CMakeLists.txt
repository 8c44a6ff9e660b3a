# Atmosphere description: the public JSON format (docs/atmosphere_format.md), its
# validation, and the embedded presets.
set(SKYLUT_PRESET_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/presets/earth.json
  ${CMAKE_CURRENT_SOURCE_DIR}/presets/seed.json)

# Embed the preset files verbatim (one source of truth: the .json files in presets/).
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp)
# A ';' inside a custom-command argument does not survive every generator (Makefiles turn it
# into a space), so the list travels '|'-separated; embed_files.cmake accepts both.
string(REPLACE ";" "|" _preset_files_arg "${SKYLUT_PRESET_FILES}")
add_custom_command(
  OUTPUT ${_gen}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${_gen}" "-DFILES=${_preset_files_arg}"
          -DHEADER=embedded_presets.hpp -DNAMESPACE=skylut::detail
          -DFUNCTION=embedded_presets -DKEY=stem
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${SKYLUT_PRESET_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding atmosphere presets"
  VERBATIM)

add_library(skylut_atmosphere
  src/atmosphere_json.cpp
  src/json_document.cpp
  src/validate.cpp
  src/presets.cpp
  ${_gen})
target_include_directories(skylut_atmosphere PUBLIC include PRIVATE src)
target_link_libraries(skylut_atmosphere
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE skylut_compile_options)
