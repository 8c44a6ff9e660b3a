# skylut_embed_files(OUT <generated.cpp> HEADER <h> NAMESPACE <ns> FUNCTION <fn> KEY stem|name
#                    FILES <file>...)
# Adds the build rule that embeds FILES verbatim into OUT with cmake/embed_files.cmake (see
# there). A ';' inside a custom-command argument does not survive every generator (Makefiles
# turn it into a space), so the list travels '|'-separated.
function(skylut_embed_files)
  cmake_parse_arguments(E "" "OUT;HEADER;NAMESPACE;FUNCTION;KEY" "FILES" ${ARGN})
  string(REPLACE ";" "|" _files_arg "${E_FILES}")
  add_custom_command(
    OUTPUT ${E_OUT}
    COMMAND ${CMAKE_COMMAND} "-DOUT=${E_OUT}" "-DFILES=${_files_arg}"
            -DHEADER=${E_HEADER} -DNAMESPACE=${E_NAMESPACE} -DFUNCTION=${E_FUNCTION}
            -DKEY=${E_KEY} -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${E_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "Embedding ${E_FUNCTION}"
    VERBATIM)
endfunction()
