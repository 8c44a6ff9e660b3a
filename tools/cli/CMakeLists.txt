# The command implementations, as a library (tests and tools call them directly).
add_library(skylut_cli
  src/atmosphere_source.cpp
  src/geometry_csv.cpp
  src/eval_command.cpp
  src/irradiance_command.cpp
  src/geometry_set_command.cpp
  src/bake_command.cpp
  src/accuracy_command.cpp
  src/render_command.cpp
  src/bench_command.cpp
  src/frames_bench_command.cpp
  src/did_you_mean.cpp
  src/progress_reporter.cpp
  src/bake_progress.cpp
  src/params_command.cpp
  src/export_command.cpp)
target_include_directories(skylut_cli PUBLIC include)
target_link_libraries(skylut_cli
  PUBLIC skylut_reference skylut_atmosphere skylut_runtime_cpp skylut_generator skylut_version
         skylut_render
  PRIVATE skylut_accuracy skylut_shared_math nlohmann_json::nlohmann_json skylut_compile_options skylut_bench)

# The one executable: argument parsing only.
add_executable(skylut src/main.cpp src/usage_error.cpp)
# build/bin/skylut: the path the README and scripts use.
set_target_properties(skylut PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(skylut PRIVATE skylut_cli CLI11::CLI11 skylut_compile_options)
# `skylut view` (tools/viewer/, docs/viewer.md) when it was built; otherwise skylut has no `view`.
if(TARGET skylut_viewer)
  target_link_libraries(skylut PRIVATE skylut_viewer)
  target_compile_definitions(skylut PRIVATE SKYLUT_HAVE_VIEWER=1)
endif()
# `cmake --install`: bin/skylut (static libraries: the executable needs nothing from lib/).
install(TARGETS skylut RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
