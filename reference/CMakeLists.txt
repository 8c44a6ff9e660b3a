# The double-precision reference integral (docs/reference.md) and the fixed geometry sets that
# accuracy figures and benchmarks are measured over.
add_library(skylut_reference
  src/reference_integrator.cpp
  src/batch.cpp
  src/geometry_set.cpp
  src/multiple_scattering.cpp
  src/sky_irradiance.cpp)
target_include_directories(skylut_reference PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(skylut_reference
  PUBLIC skylut_atmosphere
  PRIVATE skylut_shared_math Threads::Threads $<BUILD_INTERFACE:skylut_compile_options>)
# The package (cmake/SkylutInstall.cmake): skylut::reference, headers into include/skylut/.
skylut_install_library(skylut_reference NAME reference SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
