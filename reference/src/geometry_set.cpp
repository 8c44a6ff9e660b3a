#include "skylut/reference/geometry_set.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace skylut::reference {
namespace {
// SplitMix64 (Steele, Lea & Flood 2014): tiny, fully specified, good enough for sampling.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};
}  // namespace

std::vector<Geometry> accuracy_geometry_set(double bottom_radius_m, double thickness_m,
                                            std::size_t count, double max_sun_zenith_deg,
                                            std::uint64_t seed) {
  return domain_geometry_set(bottom_radius_m, 0.0, thickness_m, 0.0, max_sun_zenith_deg, count, seed);
}

std::vector<Geometry> domain_geometry_set(double bottom_radius_m, double altitude_min_m,
                                          double altitude_max_m, double sun_zenith_min_deg,
                                          double sun_zenith_max_deg, std::size_t count,
                                          std::uint64_t seed) {
  SplitMix64 rng{seed};
  std::vector<Geometry> out;
  out.reserve(count);
  const double deg = 180.0 / std::numbers::pi;
  for (std::size_t i = 0; i < count; ++i) {
    Geometry g;
    const double u = rng.uniform();
    g.altitude_m = altitude_min_m + (altitude_max_m - altitude_min_m) * u * u;
    if (rng.uniform() < 0.3) {
      // Horizon zenith angle: 90 deg + dip, cos(zenith) = -sqrt(h (2R + h)) / (R + h).
      const double h = g.altitude_m, R = bottom_radius_m;
      const double horizon = std::acos(-std::sqrt(h * (2.0 * R + h)) / (R + h)) * deg;
      g.view_zenith_deg = std::clamp(horizon + (2.0 * rng.uniform() - 1.0), 0.0, 180.0);
    } else {
      g.view_zenith_deg = 180.0 * rng.uniform();
    }
    g.sun_zenith_deg = sun_zenith_min_deg + (sun_zenith_max_deg - sun_zenith_min_deg) * rng.uniform();
    g.azimuth_deg = 360.0 * rng.uniform();
    out.push_back(g);
  }
  return out;
}

}  // namespace skylut::reference
