#include "kernel_source.hpp"

#include <stdexcept>

namespace skylut::generator::detail {

std::string generator_program_source() {
  // The order the shared math needs: ray_sphere before mapping (mapping uses distances).
  static const char* kOrder[] = {"prelude.cl",   "ray_sphere.glsl", "phase.glsl",
                                 "density.glsl", "mapping.glsl",    "bake.cl"};
  const auto& files = embedded_kernel_files();
  std::string source;
  for (const char* name : kOrder) {
    bool found = false;
    for (const auto& [key, text] : files) {
      if (key != name) continue;
      source += "#line 1 \"" + key + "\"\n" + text + "\n";
      found = true;
    }
    if (!found) throw std::logic_error(std::string("kernel file not embedded: ") + name);
  }
  return source;
}

}  // namespace skylut::generator::detail
