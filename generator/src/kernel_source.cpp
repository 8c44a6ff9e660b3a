#include "kernel_source.hpp"

#include <stdexcept>

namespace skylut::generator::detail {

std::string generator_program_source() {
  for (const auto& [name, text] : embedded_kernel_files())
    if (name == "skylut_kernels.cl") return text;
  throw std::logic_error("kernel program not embedded: skylut_kernels.cl");
}

}  // namespace skylut::generator::detail
