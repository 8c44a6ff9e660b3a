# The math shared by C++, OpenCL C and GLSL, written once in their common subset
# (see shared_math/README.md). C++ consumers include shared_math.hpp.
add_library(skylut_shared_math INTERFACE)
target_include_directories(skylut_shared_math INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
