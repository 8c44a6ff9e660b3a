// The aerial-perspective volume's shape checks and per-frame block.
#include "skylut/runtime_cpp/aerial.hpp"

#include <stdexcept>
#include <string>

namespace skylut::runtime_cpp {
namespace {

void check_int(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw std::invalid_argument(std::string("aerial volume: ") + field + " = " + std::to_string(value) +
                                "; allowed: " + std::to_string(lo) + ".." + std::to_string(hi));
}

}  // namespace

void validate(const AerialVolumeShape& s, int blocks) {
  // 256 texels per axis: the 3D texture size GLSL ES 3.00 guarantees (the width is blocks x size_nu).
  check_int("blocks", blocks, 3, 4);
  check_int("size_nu", s.size_nu, 2, 256 / blocks);
  check_int("size_mu", s.size_mu, 2, 256);
  check_int("slices", s.slices, 2, 256);
  check_int("steps_per_slice", s.steps_per_slice, 1, 64);
  if (!(s.near_m > 0.0) || !(s.far_m > s.near_m))
    throw std::invalid_argument("aerial volume: near_m = " + std::to_string(s.near_m) + ", far_m = " +
                                std::to_string(s.far_m) + "; allowed: 0 < near_m < far_m");
}

SkylutAerialBlock make_aerial_block(const AerialVolumeShape& s, double altitude_m, double mu_s, int blocks) {
  validate(s, blocks);
  SkylutAerialBlock b;
  b.size_nu = static_cast<float>(s.size_nu);
  b.size_mu = static_cast<float>(s.size_mu);
  b.slices = static_cast<float>(s.slices);
  b.steps_per_slice = static_cast<float>(s.steps_per_slice);
  b.near_m = static_cast<float>(s.near_m);
  b.far_m = static_cast<float>(s.far_m);
  b.altitude_m = static_cast<float>(altitude_m);
  b.mu_s = static_cast<float>(mu_s);
  return b;
}

}  // namespace skylut::runtime_cpp
