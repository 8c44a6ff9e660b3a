// Fixed, reproducible sets of view geometries over which accuracy and speed are measured, so
// that every figure in docs/ can be regenerated exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "skylut/reference.hpp"

namespace skylut {

// `count` geometries for a planet of radius `bottom_radius_m` and an atmosphere `thickness_m`
// thick: altitudes 0..thickness (denser near the ground: h = thickness * u^2), view zenith
// uniform over [0, 180] deg for 70 % of them and within +-1 deg of the local horizon for 30 %,
// sun zenith uniform over [0, max_sun_zenith_deg], azimuth uniform over [0, 360).
// Deterministic for a given seed on every platform (own generator and mapping, no
// std::*_distribution, whose output the C++ standard leaves to the implementation).
std::vector<Geometry> accuracy_geometry_set(double bottom_radius_m, double thickness_m,
                                            std::size_t count = 10000,
                                            double max_sun_zenith_deg = 120.0,
                                            std::uint64_t seed = 20261213);

}  // namespace skylut
