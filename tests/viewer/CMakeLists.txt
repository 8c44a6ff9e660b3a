# `skylut view` (tools/viewer/, docs/viewer.md). Two programs:
#   skylut_viewer_tests          script parser, camera, parameter table: no display (viewer;unit)
#   skylut_viewer_display_tests  the skylut executable under a private Xvfb with Mesa's software
#                                OpenGL (viewer;gl); every test that needs a display skips, with
#                                a message, where no X server can be started.
if(NOT TARGET skylut_viewer)
  return()  # SKYLUT_BUILD_VIEWER off or its packages missing (tools/viewer/CMakeLists.txt said why)
endif()

add_executable(skylut_viewer_tests test_viewer_core.cpp)
target_link_libraries(skylut_viewer_tests PRIVATE skylut_viewer_core skylut_atmosphere skylut_compile_options
  GTest::gtest_main)
gtest_discover_tests(skylut_viewer_tests DISCOVERY_TIMEOUT 60)
# Two labels: set after discovery (gtest_discover_tests splits list-valued properties; see
# tests/CMakeLists.txt).
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_viewer_tests_labels.cmake"
  "if(skylut_viewer_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_viewer_tests_TESTS} PROPERTIES LABELS \"viewer;unit\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_viewer_tests_labels.cmake")

add_executable(skylut_viewer_display_tests test_viewer_display.cpp)
target_link_libraries(skylut_viewer_display_tests PRIVATE skylut_atmosphere skylut_runtime_cpp
  skylut_compile_options OpenImageIO::OpenImageIO GTest::gtest_main)
target_compile_definitions(skylut_viewer_display_tests PRIVATE SKYLUT_EXE="$<TARGET_FILE:skylut>")
add_dependencies(skylut_viewer_display_tests skylut)
gtest_discover_tests(skylut_viewer_display_tests DISCOVERY_TIMEOUT 60)
# A GTEST_SKIP (no Xvfb, no OpenCL) shows as skipped in CTest, not as passed.
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/skylut_viewer_display_tests_labels.cmake"
  "if(skylut_viewer_display_tests_TESTS)\n"
  "  set_tests_properties(\${skylut_viewer_display_tests_TESTS} PROPERTIES LABELS \"viewer;gl\"\n"
  "    SKIP_REGULAR_EXPRESSION \"\\\\[  SKIPPED \\\\]\" TIMEOUT 120 ENVIRONMENT \"MESA_SHADER_CACHE_DISABLE=true\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/skylut_viewer_display_tests_labels.cmake")
