find_package(benchmark REQUIRED CONFIG)
# Speed is measured here, never in tests. Run: build/tools/microbench/skylut_bench_reference
add_executable(skylut_bench_reference bench_reference.cpp)
target_link_libraries(skylut_bench_reference PRIVATE
  skylut_reference skylut_atmosphere benchmark::benchmark skylut_compile_options)

add_executable(skylut_bench_bake bench_bake.cpp)
target_link_libraries(skylut_bench_bake PRIVATE
  skylut_generator skylut_reference skylut_atmosphere benchmark::benchmark skylut_compile_options)

# GPU cost per pixel of the runtime's methods against their error (Vulkan; lavapipe here).
add_executable(skylut_bench_gpu_sky bench_gpu_sky.cpp)
target_link_libraries(skylut_bench_gpu_sky PRIVATE
  skylut_render skylut_generator skylut_reference benchmark::benchmark skylut_compile_options)
