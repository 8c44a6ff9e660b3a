# skylut_install_library(<target> NAME <name> SET <core|generator|vulkan|render>
#                        [HEADERS <dir>])
# Installs one library of the package (docs/integrating.md): the archive into lib/, exported as
# skylut::<NAME> in the export set SET, and the headers found under HEADERS (*.hpp and the
# *.glsl the shared math includes, with their folders) into include/. Each SET becomes one
# targets file that skylutConfig.cmake loads only when the packages that set links are found,
# so a consumer of lut_formats alone never needs OpenCL, Vulkan or glslang.
# skylut::<NAME> is also defined here as an ALIAS, so code written against the package builds
# unchanged inside this tree (add_subdirectory).
# A static library's PRIVATE links are exported too (as $<LINK_ONLY:...>): every project target
# an installed library links must itself be installed with this function, or be linked as
# $<BUILD_INTERFACE:target> when it only carries build flags (skylut_compile_options), else
# CMake stops at configure with "requires target ... that is not in any export set".
include(GNUInstallDirs)

# The GLSL runtime's place under the prefix: the include tree and the flattened dialect files.
set(SKYLUT_INSTALL_GLSLDIR ${CMAKE_INSTALL_DATADIR}/skylut/glsl)

function(skylut_install_library target)
  cmake_parse_arguments(A "" "NAME;SET;HEADERS" "" ${ARGN})
  if(NOT A_NAME OR NOT A_SET)
    message(FATAL_ERROR "skylut_install_library(${target}): NAME and SET are required")
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${A_NAME})
  add_library(skylut::${A_NAME} ALIAS ${target})
  # INCLUDES DESTINATION puts <prefix>/include on the exported target's include path; the build
  # tree's own include directories are BUILD_INTERFACE-only, so no source path is exported.
  install(TARGETS ${target} EXPORT skylut-${A_SET}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(A_HEADERS)
    install(DIRECTORY ${A_HEADERS}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
            FILES_MATCHING PATTERN "*.hpp" PATTERN "*.glsl")
  endif()
  get_property(_sets GLOBAL PROPERTY SKYLUT_EXPORT_SETS)
  if(NOT A_SET IN_LIST _sets)
    set_property(GLOBAL APPEND PROPERTY SKYLUT_EXPORT_SETS ${A_SET})
  endif()
endfunction()
