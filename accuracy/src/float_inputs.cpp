#include "skylut/accuracy/float_inputs.hpp"

#include <cmath>
#include <numbers>

namespace skylut::accuracy {

std::vector<reference::Geometry> float_input_geometries(const std::vector<reference::Geometry>& set) {
  std::vector<reference::Geometry> out(set.begin(), set.end());
  for (reference::Geometry& g : out) {
    g.altitude_m = static_cast<float>(g.altitude_m);
    const float mu = static_cast<float>(std::cos(g.view_zenith_deg * std::numbers::pi / 180.0));
    g.view_zenith_deg = std::acos(static_cast<double>(mu)) * 180.0 / std::numbers::pi;
  }
  return out;
}

}  // namespace skylut::accuracy
