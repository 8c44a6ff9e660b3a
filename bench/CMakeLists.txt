# The benchmark sweep behind `skylut bench` (bench/include/skylut/bench/bench_suite.hpp): configurations,
# the measurement on the OpenCL and Vulkan devices, the analysis and the reports.
add_library(skylut_bench
  src/configs.cpp
  src/sweep.cpp
  src/analysis.cpp
  src/report.cpp
  src/profile_bench.cpp
  src/frame_bench.cpp
  src/multiple_scattering_bench.cpp)
target_include_directories(skylut_bench PUBLIC include)
target_link_libraries(skylut_bench
  PUBLIC skylut_generator skylut_reference skylut_atmosphere skylut_runtime_cpp skylut_accuracy
  PRIVATE skylut_render skylut_vulkan skylut_version nlohmann_json::nlohmann_json OpenSSL::Crypto
          skylut_compile_options)
