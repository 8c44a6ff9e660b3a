# `skylut view` (docs/viewer.md): the interactive viewer as a library, skylut_viewer, which the
# skylut executable links. Needs GLFW 3, Dear ImGui with its GLFW and OpenGL 3 backends
# (Debian's libimgui-dev ships them in libimgui.a) and OpenGL; without any of them the viewer
# is left out with a message and `skylut view` reports that it was not built.
find_package(glfw3 3.3 CONFIG QUIET)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL QUIET)
# imgui.pc brings its dependency stb (libstb: ImGui's font rasteriser and rectangle packer).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(SKYLUT_IMGUI QUIET IMPORTED_TARGET imgui)
endif()
find_path(SKYLUT_IMGUI_BACKENDS_DIR imgui_impl_glfw.h PATH_SUFFIXES imgui/backends)
set(_missing)
if(NOT glfw3_FOUND)
  list(APPEND _missing "GLFW 3.3 (libglfw3-dev)")
endif()
if(NOT OpenGL_FOUND OR NOT TARGET OpenGL::GL)
  list(APPEND _missing "OpenGL (libgl-dev)")
endif()
if(NOT SKYLUT_IMGUI_FOUND OR NOT SKYLUT_IMGUI_BACKENDS_DIR)
  list(APPEND _missing "Dear ImGui with backends (libimgui-dev)")
endif()
if(_missing)
  string(REPLACE ";" ", " _missing "${_missing}")
  message(WARNING "SKYLUT_BUILD_VIEWER: ${_missing} not found: `skylut view` is not built "
                  "(scripts/install_deps.sh installs them)")
  set(SKYLUT_BUILD_VIEWER OFF PARENT_SCOPE)
  return()
endif()

# The flattened GLSL 330 runtime and the viewer's shaders, embedded (no files at run time).
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/embedded_viewer_shaders.cpp)
skylut_embed_files(OUT ${_gen} HEADER viewer_shaders.hpp NAMESPACE skylut::viewer::detail
                   FUNCTION embedded_viewer_shaders KEY name
                   FILES ${SKYLUT_GLSL_DIR}/skylut_glsl330.glsl
                         ${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky_view.vert
                         ${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky_view.frag
                         ${CMAKE_CURRENT_SOURCE_DIR}/shaders/skyview_build.frag)

# The display-free parts (parameters, script, camera): unit-tested without X.
add_library(skylut_viewer_core src/params.cpp src/script.cpp src/camera.cpp src/options.cpp)
target_include_directories(skylut_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skylut_viewer_core PUBLIC skylut_atmosphere
  PRIVATE skylut_runtime_cpp nlohmann_json::nlohmann_json skylut_compile_options)  # scene profiles

add_library(skylut_viewer src/viewer_app.cpp src/bake_worker.cpp src/skyview_pass.cpp ${_gen})
add_dependencies(skylut_viewer skylut_glsl)
target_include_directories(skylut_viewer PRIVATE src ${CMAKE_CURRENT_BINARY_DIR})
# ImGui's headers are third-party code: SYSTEM, so the project's warnings do not apply there.
target_include_directories(skylut_viewer SYSTEM PRIVATE ${SKYLUT_IMGUI_INCLUDE_DIRS} ${SKYLUT_IMGUI_BACKENDS_DIR})
target_link_libraries(skylut_viewer
  PUBLIC skylut_viewer_core
  PRIVATE skylut_generator skylut_runtime_cpp skylut_render skylut_accuracy PkgConfig::SKYLUT_IMGUI glfw OpenGL::GL
          Threads::Threads ${CMAKE_DL_LIBS} skylut_compile_options)
