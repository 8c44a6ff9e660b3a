// The stress suite's inputs (docs/testing.md): the parameter extremes (one atmosphere per set)
// and the geometry extremes (a fixed grid per atmosphere), shared by every stress test so that
// the reference, the tables, the CPU sampler and the GLSL runtime see the same cases.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::stress {

inline constexpr double kPi = std::numbers::pi;
inline double degrees(double rad) { return rad * 180.0 / kPi; }
inline double radians(double deg) { return deg * kPi / 180.0; }

// One parameter extreme: a name (the test's parameter) and the atmosphere. Where the generator's
// quadrature does not resolve a set (it warns: coefficients x1000, docs/accuracy.md) the table
// checks are the invariants only (finite, ranges, monotonicity); the tests read the warnings.
struct ParameterSet {
  std::string name;
  atmosphere::Atmosphere atmosphere;
};

inline atmosphere::Atmosphere scaled_coefficients(atmosphere::Atmosphere a, double factor) {
  for (atmosphere::ScatteringComponent* c : {&a.rayleigh, &a.mie})
    for (int i = 0; i < 3; ++i) {
      c->scattering_per_m[i] *= factor;
      c->extinction_per_m[i] *= factor;
    }
  return a;
}

// The parameter extremes, each a change of the `earth` preset.
inline std::vector<ParameterSet> parameter_sets() {
  const atmosphere::Atmosphere earth = atmosphere::preset_atmosphere("earth");
  std::vector<ParameterSet> out;
  auto add = [&](std::string name, atmosphere::Atmosphere a) {
    a.name = name;
    atmosphere::validate_atmosphere(a, name);
    out.push_back({std::move(name), std::move(a)});
  };
  add("earth", earth);
  for (auto [name, g] : {std::pair{"g_0", 0.0}, std::pair{"g_0_99", 0.99}, std::pair{"g_0_999", 0.999},
                         std::pair{"g_minus_0_9", -0.9}}) {
    atmosphere::Atmosphere a = earth;
    a.mie_phase.g = g;
    add(name, a);
  }
  {
    atmosphere::Atmosphere a = earth;  // Henyey-Greenstein at the sharpest g as well (the other phase model)
    a.mie_phase = {atmosphere::PhaseType::henyey_greenstein, 0.999};
    add("hg_g_0_999", a);
  }
  add("coefficients_x0_001", scaled_coefficients(earth, 1e-3));
  add("coefficients_x1000", scaled_coefficients(earth, 1e3));  // optically thick: invariants only
  {
    atmosphere::Atmosphere a = earth;
    a.mie = {};
    add("no_mie", a);
  }
  {
    atmosphere::Atmosphere a = earth;
    a.rayleigh = {};
    add("no_rayleigh", a);
  }
  {
    atmosphere::Atmosphere a = earth;  // a vacuum shell: valid, no extinction and no scattering at all
    a.rayleigh = {};
    a.mie = {};
    a.absorption = {};  // nor the earth's ozone layer
    add("vacuum", a);
  }
  {
    // Radius 1 km, atmosphere 100 m: the earth's profile shrunk 1000 times in height (scale
    // heights 8 m and 1.2 m), the earth's coefficients.
    atmosphere::Atmosphere a = earth;
    a.bottom_radius_m = 1000.0;
    a.top_radius_m = 1100.0;
    a.rayleigh.density.scale_height_m = 8.0;
    a.mie.density.scale_height_m = 1.2;
    add("tiny_planet", a);
  }
  {
    atmosphere::Atmosphere a = earth;  // 70,000 km (Jupiter-sized) with the earth's 100 km of air
    a.bottom_radius_m = 7.0e7;
    a.top_radius_m = 7.0e7 + 1.0e5;
    add("giant_planet", a);
  }
  {
    // An atmosphere thicker than the planet's radius: R = 1000 km, 1500 km of air, scale heights
    // 300 km / 50 km so that the air fills the shell, coefficients 1/20 of the earth's (vertical
    // optical depth ~0.5 in blue).
    atmosphere::Atmosphere a = scaled_coefficients(earth, 0.05);
    a.bottom_radius_m = 1.0e6;
    a.top_radius_m = 2.5e6;
    a.rayleigh.density.scale_height_m = 3.0e5;
    a.mie.density.scale_height_m = 5.0e4;
    add("thick_shell", a);
  }
  return out;
}

inline ParameterSet parameter_set(const std::string& name) {
  for (ParameterSet& p : parameter_sets())
    if (p.name == name) return p;
  throw std::invalid_argument("no stress parameter set " + name);
}

inline std::vector<std::string> parameter_set_names() {
  std::vector<std::string> out;
  for (const ParameterSet& p : parameter_sets()) out.push_back(p.name);
  return out;
}

// Cosine of the geometric horizon at altitude h (clamped to the ground), in double.
inline double horizon_mu(double R, double h) {
  h = std::max(h, 0.0);
  return -std::sqrt(h * (2 * R + h)) / (R + h);
}

// One geometry of the grid and what it is (for messages).
struct Case {
  reference::Geometry geometry;  // degrees: what the reference and CpuSampler::sample take
  std::string what;   // "h=1mm view=horizon-1e-6 sun=-6deg az=90"
  double mu() const { return std::cos(radians(geometry.view_zenith_deg)); }
  double mu_s() const { return std::cos(radians(geometry.sun_zenith_deg)); }
  double nu() const { return std::clamp(reference::view_sun_cosine(geometry), -1.0, 1.0); }
};

struct NamedValue {
  std::string name;
  double value;
};

// The camera altitudes: below the ground, exactly on it, 1 mm above, the middle of
// the shell, exactly at the top, 1 m above it, 10 planet radii away.
inline std::vector<NamedValue> stress_altitudes(const atmosphere::Atmosphere& a) {
  const double H = a.thickness_m(), R = a.bottom_radius_m;
  return {{"-100m", -100.0}, {"0", 0.0},         {"1mm", 1e-3},          {"H/2", 0.5 * H},
          {"H", H},          {"H+1m", H + 1.0}, {"10R", 10.0 * R}};
}

// View zenith angles (radians) at an altitude: straight up and down, two generic ones, the
// geometric horizon and +-1e-3, +-1e-6 rad around it; from outside the shell also the limb of
// the top sphere (the ray tangent to it) and +-1e-3, +-1e-6 rad around it.
inline std::vector<NamedValue> stress_views(const atmosphere::Atmosphere& a, double h) {
  const double R = a.bottom_radius_m, Rt = a.top_radius_m;
  const double horizon = std::acos(horizon_mu(R, h));
  std::vector<NamedValue> out = {{"up", 0.0},       {"down", kPi},
                                 {"60deg", radians(60)}, {"120deg", radians(120)},
                                 {"horizon", horizon}};
  for (double e : {1e-3, 1e-6}) {
    char tag[32];
    std::snprintf(tag, sizeof tag, "horizon+%g", e);  // + : larger zenith angle (below)
    out.push_back({tag, horizon + e});
    std::snprintf(tag, sizeof tag, "horizon-%g", e);
    out.push_back({tag, horizon - e});
  }
  if (h > a.thickness_m()) {
    const double limb = kPi - std::asin(Rt / (R + h));
    out.push_back({"limb", limb});
    for (double e : {1e-3, 1e-6}) {
      char tag[32];
      std::snprintf(tag, sizeof tag, "limb+%g", e);
      out.push_back({tag, limb + e});
      std::snprintf(tag, sizeof tag, "limb-%g", e);
      out.push_back({tag, limb - e});
    }
  }
  for (NamedValue& v : out) v.value = std::clamp(v.value, 0.0, kPi);
  return out;
}

// The whole grid for one atmosphere: altitudes x views x suns, the suns being the zenith,
// 30 deg up, the horizon (of the ground and of the camera's altitude), 1, 6, 12, 18 and 30 deg
// below it, each at azimuths 0, 90 and 180 deg from the view, plus the sun along and against
// the view direction.
inline std::vector<Case> stress_grid(const atmosphere::Atmosphere& a) {
  std::vector<Case> out;
  const double R = a.bottom_radius_m;
  for (const NamedValue& alt : stress_altitudes(a)) {
    const double local_horizon_deg = degrees(std::acos(horizon_mu(R, alt.value)));
    std::vector<NamedValue> suns = {{"zenith", 0.0},      {"+30deg", 60.0},   {"horizon", 90.0},
                                    {"local-horizon", local_horizon_deg},
                                    {"-1deg", 91.0},      {"-6deg", 96.0},    {"-12deg", 102.0},
                                    {"-18deg", 108.0},    {"-30deg", 120.0}};
    for (const NamedValue& view : stress_views(a, alt.value)) {
      const double vz = degrees(view.value);
      auto push = [&](double sz, double az, const std::string& sun) {
        Case c;
        c.geometry = {alt.value, vz, std::clamp(sz, 0.0, 180.0), az};
        c.what = "h=" + alt.name + " view=" + view.name + " sun=" + sun;
        out.push_back(std::move(c));
      };
      for (const NamedValue& sun : suns)
        for (double az : {0.0, 90.0, 180.0}) push(sun.value, az, sun.name + " az=" + std::to_string(int(az)));
      push(vz, 0.0, "along-view");
      push(180.0 - vz, 180.0, "against-view");
    }
  }
  return out;
}

inline bool finite3(const atmosphere::Rgb& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace skylut::stress
