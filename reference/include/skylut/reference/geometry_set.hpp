// Fixed, reproducible sets of view geometries over which accuracy and speed are measured, so
// that every figure in docs/ can be regenerated exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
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

// Where a geometry set concentrates (`skylut geometry-set --focus`, docs/accuracy.md):
// - uniform: accuracy_geometry_set / domain_geometry_set above;
// - twilight: the golden hour and the blue hour near the ground: >= 85 % of the suns at zenith
//   85-100 deg (the exact values 89, 90, 90.5, 91 and 92 deg recur), 55 % of the views within
//   +-2 deg of the local horizon (a fifth of those exactly +-0.01 deg off it, three tenths within
//   +-0.05 deg), altitudes 0-20 km as 20 km * u^3 (the exact altitudes 0, 1, 10 and 100 m
//   recur), azimuths 0-180 deg with both ends recurring exactly;
// - horizon: 85 % of the views within +-2 deg of the local horizon (split as for twilight),
//   suns and altitudes as in the uniform set.
enum class GeometryFocus { uniform, twilight, horizon };
const char* to_string(GeometryFocus focus);                             // "uniform", ...
std::optional<GeometryFocus> parse_geometry_focus(std::string_view text);  // the inverse

// `count` geometries of `focus` inside a domain: altitudes [altitude_min_m, altitude_max_m],
// sun zeniths [sun_zenith_min_deg, sun_zenith_max_deg]. Twilight's sun band and altitude cap
// are intersected with the domain (a domain without sun zeniths in 85-100 deg keeps the
// domain's); the recurring exact values appear when they lie inside it, each at least once for
// count >= 100. uniform is exactly domain_geometry_set. Deterministic like it.
std::vector<Geometry> focus_geometry_set(GeometryFocus focus, double bottom_radius_m,
                                         double altitude_min_m, double altitude_max_m,
                                         double sun_zenith_min_deg, double sun_zenith_max_deg,
                                         std::size_t count = 10000,
                                         std::uint64_t seed = 20261213);

}  // namespace skylut::reference
