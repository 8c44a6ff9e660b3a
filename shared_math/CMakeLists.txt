# The math shared by C++, OpenCL C and GLSL, written once in their common subset
# (see shared_math/README.md). C++ consumers include shared_math.hpp.
add_library(skylut_shared_math INTERFACE)
target_include_directories(skylut_shared_math INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# Installed as include/skylut_math/: shared_math.hpp with the .glsl files it includes.
skylut_install_library(skylut_shared_math NAME shared_math SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR})
