// The OpenCL program text: prelude.cl, the shared math files and bake.cl, embedded at build
// time (cmake/embed_files.cmake) so the executable needs no source tree at run time.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace skylut::generator::detail {

const std::vector<std::pair<std::string, std::string>>& embedded_kernel_files();

// prelude + shared math (in dependency order) + kernels, with #line markers so build logs
// name the original file.
std::string generator_program_source();

}  // namespace skylut::generator::detail
