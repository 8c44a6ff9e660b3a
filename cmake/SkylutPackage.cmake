# The installed package (docs/integrating.md): the export sets of skylut_install_library()
# (cmake/SkylutInstall.cmake), the CMake package config with its version file, the pkg-config
# file of the format reader, and the docs. Included at the end of the top-level CMakeLists.txt,
# once every library has registered its export set. Everything is relative to the prefix, so
# an installed tree can be moved (tests/consumer/run_consumer_test.sh checks it).
include(CMakePackageConfigHelpers)

set(SKYLUT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/skylut)

# The table schema and mapping versions are versioned apart from the package
# (docs/public_surface.md); read them from their one definition so the config cannot disagree.
file(STRINGS ${PROJECT_SOURCE_DIR}/lut_formats/include/skylut/lut_formats/lut_file.hpp _schema
     REGEX "kSchemaVersion = [0-9]+;")
string(REGEX REPLACE ".*= ([0-9]+).*" "\\1" SKYLUT_TABLE_SCHEMA_VERSION "${_schema}")
file(STRINGS ${PROJECT_SOURCE_DIR}/lut_formats/include/skylut/lut_formats/lut_file.hpp _mapping
     REGEX "kMappingVersion = [0-9]+;")
string(REGEX REPLACE ".*= ([0-9]+).*" "\\1" SKYLUT_TABLE_MAPPING_VERSION "${_mapping}")
if(NOT SKYLUT_TABLE_SCHEMA_VERSION MATCHES "^[0-9]+$" OR NOT SKYLUT_TABLE_MAPPING_VERSION MATCHES "^[0-9]+$")
  message(FATAL_ERROR "cannot read kSchemaVersion / kMappingVersion from lut_file.hpp")
endif()

get_property(_sets GLOBAL PROPERTY SKYLUT_EXPORT_SETS)
foreach(_set IN LISTS _sets)
  install(EXPORT skylut-${_set}-targets NAMESPACE skylut::
          FILE skylut-${_set}-targets.cmake DESTINATION ${SKYLUT_INSTALL_CMAKEDIR})
endforeach()

configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/skylutConfig.cmake.in ${PROJECT_BINARY_DIR}/pkg/skylutConfig.cmake
  INSTALL_DESTINATION ${SKYLUT_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR SKYLUT_INSTALL_GLSLDIR CMAKE_INSTALL_DOCDIR)
# Semantic versioning (docs/public_surface.md): before 1.0 a minor release may break the
# public surface, so 0.y accepts only 0.y.*; from 1.0 on, the same major version.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_compatibility SameMinorVersion)
else()
  set(_compatibility SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pkg/skylutConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${_compatibility})
install(FILES ${PROJECT_BINARY_DIR}/pkg/skylutConfig.cmake ${PROJECT_BINARY_DIR}/pkg/skylutConfigVersion.cmake
        DESTINATION ${SKYLUT_INSTALL_CMAKEDIR})

# pkg-config, for build systems other than CMake: the format reader and engine-table loader
# (skylut_runtime_cpp + skylut_scene_profiles + skylut_lut_formats + skylut_atmosphere), whose dependencies all ship .pc files on Debian 12.
# prefix is found from the .pc file's own place (${pcfiledir}), not written in: relocatable.
file(RELATIVE_PATH SKYLUT_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" SKYLUT_PC_TO_PREFIX "${SKYLUT_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/skylut.pc.in ${PROJECT_BINARY_DIR}/pkg/skylut.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pkg/skylut.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/consumer DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples
        PATTERN "build*" EXCLUDE)
