# The GLSL runtime (docs/glsl_api.md). At build time:
#   share/skylut/glsl/                  the include tree (skylut.glsl, its parts, skylut_math/)
#   share/skylut/glsl/skylut_glsl<dialect>.glsl   one flattened file per dialect
# in the build directory, the same layout `cmake --install` will use.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(SKYLUT_RUNTIME_GLSL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_prelude.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_params.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_tables.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_sky.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_raymarch.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_skyview.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_aerial.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/skylut_irradiance.glsl)
file(GLOB SKYLUT_SHARED_MATH_GLSL_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shared_math/skylut_math/*.glsl)

set(SKYLUT_GLSL_DIR ${CMAKE_BINARY_DIR}/share/skylut/glsl)
set(SKYLUT_GLSL_DIR ${SKYLUT_GLSL_DIR} PARENT_SCOPE)
set(_outputs)
foreach(dialect 330 300es 450)
  set(_out ${SKYLUT_GLSL_DIR}/skylut_glsl${dialect}.glsl)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/flatten_glsl.py
            --entry ${CMAKE_CURRENT_SOURCE_DIR}/skylut.glsl
            --include-dir ${CMAKE_CURRENT_SOURCE_DIR} --include-dir ${PROJECT_SOURCE_DIR}/shared_math
            --dialect ${dialect} --version ${PROJECT_VERSION} --out ${_out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flatten_glsl.py ${SKYLUT_RUNTIME_GLSL_FILES}
            ${SKYLUT_SHARED_MATH_GLSL_FILES}
    COMMENT "Flattening the GLSL runtime for ${dialect}"
    VERBATIM)
  list(APPEND _outputs ${_out})
endforeach()
# The include tree, copied so one include directory serves `#include "skylut.glsl"`.
foreach(f ${SKYLUT_RUNTIME_GLSL_FILES})
  get_filename_component(_name ${f} NAME)
  configure_file(${f} ${SKYLUT_GLSL_DIR}/${_name} COPYONLY)
endforeach()
foreach(f ${SKYLUT_SHARED_MATH_GLSL_FILES})
  get_filename_component(_name ${f} NAME)
  configure_file(${f} ${SKYLUT_GLSL_DIR}/skylut_math/${_name} COPYONLY)
endforeach()
add_custom_target(skylut_glsl ALL DEPENDS ${_outputs})
set(SKYLUT_GLSL_FLAT_450 ${SKYLUT_GLSL_DIR}/skylut_glsl450.glsl PARENT_SCOPE)
# Installed in the same layout (docs/integrating.md): the include tree and the flattened files
# under share/skylut/glsl/ (find_package(skylut) sets skylut_GLSL_DIR to it).
install(FILES ${SKYLUT_RUNTIME_GLSL_FILES} ${_outputs} DESTINATION ${SKYLUT_INSTALL_GLSLDIR})
install(FILES ${SKYLUT_SHARED_MATH_GLSL_FILES} DESTINATION ${SKYLUT_INSTALL_GLSLDIR}/skylut_math)
