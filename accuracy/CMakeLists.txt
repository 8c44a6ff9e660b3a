# The error statistics behind every accuracy figure (docs/accuracy.md): the relative error with
# its floor, the per-geometry maximum over channels, count / median / p99 / max and the worst
# geometry, the splits (sun up, all suns, twilight, transmittance), their JSON form, and the
# median of timing lists, and a bake's verification of its own tables (through the CPU sampler).
add_library(skylut_accuracy
  src/relative_error.cpp
  src/error_statistics.cpp
  src/splits.cpp
  src/statistics_json.cpp
  src/median.cpp
  src/table_verification.cpp
  src/float_inputs.cpp)
target_include_directories(skylut_accuracy PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(skylut_accuracy
  PUBLIC skylut_reference skylut_lut_formats nlohmann_json::nlohmann_json
  PRIVATE skylut_runtime_cpp
  PRIVATE $<BUILD_INTERFACE:skylut_compile_options>)
# The package (cmake/SkylutInstall.cmake): skylut::accuracy, headers into include/skylut/accuracy/.
skylut_install_library(skylut_accuracy NAME accuracy SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
