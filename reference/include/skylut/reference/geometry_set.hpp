// Fixed, reproducible sets of view geometries over which accuracy and speed are measured, so
// that every figure in docs/ can be regenerated exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "skylut/reference/reference.hpp"

namespace skylut::reference {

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

// The same construction inside a domain (a scene profile's, docs/profiles.md): altitudes
// h_min + (h_max - h_min) u^2, sun zenith uniform over [sun_min, sun_max]; the view directions
// and azimuths as above. With h_min = 0, h_max = thickness, sun [0, max] it is exactly
// accuracy_geometry_set.
std::vector<Geometry> domain_geometry_set(double bottom_radius_m, double altitude_min_m,
                                          double altitude_max_m, double sun_zenith_min_deg,
                                          double sun_zenith_max_deg, std::size_t count = 10000,
                                          std::uint64_t seed = 20261213);

}  // namespace skylut::reference
