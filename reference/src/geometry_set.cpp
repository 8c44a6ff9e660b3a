#include "skylut/reference/geometry_set.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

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

namespace {

// Zenith angle of the local horizon seen from altitude h: cos = -sqrt(h (2R + h)) / (R + h).
double horizon_zenith_deg(double h, double R) {
  return std::acos(-std::sqrt(h * (2.0 * R + h)) / (R + h)) * 180.0 / std::numbers::pi;
}

// A view direction near the horizon; `k` (0-9) picks how near: 0 and 1 exactly +-0.01 deg off
// it, 2-4 within +-0.05 deg, the rest within +-2 deg.
double near_horizon_view_deg(double horizon_deg, std::size_t k, SplitMix64& rng) {
  const double offset = k < 2 ? (k == 0 ? 0.01 : -0.01)
                        : k < 5 ? 0.05 * (2.0 * rng.uniform() - 1.0)
                                : 2.0 * (2.0 * rng.uniform() - 1.0);
  return std::clamp(horizon_deg + offset, 0.0, 180.0);
}

double inside(double value, double lo, double hi) { return std::clamp(value, lo, hi); }

}  // namespace

const char* to_string(GeometryFocus focus) {
  switch (focus) {
    case GeometryFocus::uniform: return "uniform";
    case GeometryFocus::twilight: return "twilight";
    case GeometryFocus::horizon: return "horizon";
  }
  return "?";
}

std::optional<GeometryFocus> parse_geometry_focus(std::string_view text) {
  for (const GeometryFocus f : {GeometryFocus::uniform, GeometryFocus::twilight, GeometryFocus::horizon})
    if (text == to_string(f)) return f;
  return std::nullopt;
}

std::vector<Geometry> focus_geometry_set(GeometryFocus focus, double bottom_radius_m,
                                         double altitude_min_m, double altitude_max_m,
                                         double sun_zenith_min_deg, double sun_zenith_max_deg,
                                         std::size_t count, std::uint64_t seed) {
  if (focus == GeometryFocus::uniform)
    return domain_geometry_set(bottom_radius_m, altitude_min_m, altitude_max_m, sun_zenith_min_deg,
                               sun_zenith_max_deg, count, seed);
  SplitMix64 rng{seed ^ (focus == GeometryFocus::twilight ? 0x7477696c69676874ull : 0x686f72697a6f6eull)};
  const double R = bottom_radius_m;
  const double h0 = altitude_min_m, h1 = altitude_max_m;
  const double s0 = sun_zenith_min_deg, s1 = sun_zenith_max_deg;
  // Twilight's bands, inside the domain.
  const double band_lo = std::max(s0, 85.0), band_hi = std::min(s1, 100.0);
  const bool band = band_lo <= band_hi;
  const double cap = std::min(h1, h0 + 20e3);
  static constexpr double kSpecialSuns[] = {89.0, 90.0, 90.5, 91.0, 92.0};
  static constexpr double kSpecialAltitudes[] = {0.0, 1.0, 10.0, 100.0};
  std::vector<Geometry> out;
  out.reserve(count);
  // The shares are fixed by the index (j = i mod 20), so that they hold exactly for every
  // count that is a multiple of 20; the recurring exact values cycle with i / 20.
  for (std::size_t i = 0; i < count; ++i) {
    Geometry g;
    const std::size_t j = i % 20, cycle = i / 20;
    const double u = rng.uniform();
    if (focus == GeometryFocus::twilight) {
      // Altitude: 1 in 10 an exact special one (clamped into the domain), else dense near h0.
      g.altitude_m = j == 7 || j == 17 ? inside(h0 + kSpecialAltitudes[cycle % 4], h0, h1)
                                       : h0 + (cap - h0) * u * u * u;
      // Sun: 1 in 10 an exact special zenith, 3 in 4 the band, the rest the whole domain.
      const double special = kSpecialSuns[cycle % 5];
      if ((j == 3 || j == 13) && special >= s0 && special <= s1) g.sun_zenith_deg = special;
      else if (band && j < 17) g.sun_zenith_deg = band_lo + (band_hi - band_lo) * rng.uniform();
      else g.sun_zenith_deg = s0 + (s1 - s0) * rng.uniform();
      // Azimuth 0-180 deg (the sky is symmetric about the sun's vertical), both ends exactly.
      g.azimuth_deg = j == 5 ? 0.0 : j == 15 ? 180.0 : 180.0 * rng.uniform();
      // View: 11 in 20 near the horizon.
      const double horizon = horizon_zenith_deg(g.altitude_m, R);
      g.view_zenith_deg = j < 11 ? near_horizon_view_deg(horizon, cycle % 10, rng) : 180.0 * rng.uniform();
    } else {
      g.altitude_m = h0 + (h1 - h0) * u * u;
      const double horizon = horizon_zenith_deg(g.altitude_m, R);
      g.view_zenith_deg = j < 17 ? near_horizon_view_deg(horizon, cycle % 10, rng) : 180.0 * rng.uniform();
      g.sun_zenith_deg = s0 + (s1 - s0) * rng.uniform();
      g.azimuth_deg = 360.0 * rng.uniform();
    }
    out.push_back(g);
  }
  return out;
}

}  // namespace skylut::reference
