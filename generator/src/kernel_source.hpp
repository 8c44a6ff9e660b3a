// The OpenCL program text: generator/kernels/bake.cl with its includes (the OpenCL prelude and
// the shared math) inlined at build time by runtime_glsl/flatten_glsl.py, the one mechanism that
// also assembles the GLSL runtime, and embedded (cmake/embed_files.cmake) so the executable
// needs no source tree at run time.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace skylut::generator::detail {

// The embedded files: one, the flattened program (skylut_kernels.cl).
const std::vector<std::pair<std::string, std::string>>& embedded_kernel_files();

// The flattened program, with `#line N "file"` markers so build logs name the original file
// and line (e.g. "skylut_math/ray_sphere.glsl").
std::string generator_program_source();

}  // namespace skylut::generator::detail
