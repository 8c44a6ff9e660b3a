// Baking for the stress suite: one OpenCL generator per process, small tables per parameter
// set (64 x 16 transmittance, 8 x 16 x 8 x 4 scattering: a fraction of a second each), and the
// seam geometry of a table (docs/testing.md).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "skylut/generator/generator.hpp"
#include "stress_cases.hpp"

namespace skylut::stress {

// The small tables: big enough to have both halves of the view axis, several altitude slices,
// sun texels above and at each horizon and more than two view-sun slices.
inline generator::BakeOptions small_bake_options() {
  generator::BakeOptions o;
  o.transmittance_size_mu = 64;
  o.transmittance_size_r = 16;
  o.scattering_size_r = 8;
  o.scattering_size_mu = 16;
  o.scattering_size_mu_s = 8;
  o.scattering_size_nu = 4;
  return o;
}

// The process's generator, or the reason there is none (then the test skips).
struct GeneratorHandle {
  std::unique_ptr<generator::OpenClGenerator> generator;
  std::string skip;
};
inline GeneratorHandle& stress_generator() {
  static GeneratorHandle g = [] {
    GeneratorHandle h;
    if (generator::list_opencl_devices().empty()) {
      h.skip = "no OpenCL device (install pocl-opencl-icd): tables not baked";
      return h;
    }
    try {
      h.generator = std::make_unique<generator::OpenClGenerator>();
    } catch (const generator::GeneratorError& e) {
      h.skip = std::string("no usable OpenCL device: ") + e.what();
    }
    return h;
  }();
  return g;
}

}  // namespace skylut::stress
