// Stress suite, part 1: the double reference at the geometry extremes of every parameter
// extreme (docs/testing.md). No device needed (label `stress`).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "skylut_math/shared_math.hpp"
#include "stress_cases.hpp"

namespace {
using namespace skylut;
using namespace skylut::stress;
namespace d = skylut::shared_math::f64;

// The invariants need no accuracy, so the grid runs at 1e-5 (every bound below is in units of
// the integrator's own error estimate, which bounds its true error: docs/reference.md).
constexpr double kTolerance = 1e-5;

class StressReference : public ::testing::TestWithParam<std::string> {};

double max_rel_diff(const reference::SkySample& a, const reference::SkySample& b) {
  double e = 0.0;
  for (int c = 0; c < 3; ++c)
    for (auto [x, y] : {std::pair{a.radiance[c], b.radiance[c]}, std::pair{a.transmittance[c], b.transmittance[c]}}) {
      if (y != 0.0) e = std::max(e, std::abs(x - y) / std::abs(y));
      else if (x != 0.0) e = std::max(e, 1.0);
    }
  return e;
}

// Where the view ray starts inside the shell and how long it is there (double shared math): the
// camera clamped to the ground, or moved to its entry point when it is above the top. Whether
// it ends on the ground is the reference's own decision (`hits_ground`): at the tangent the
// classification is a matter of the last bit, and the length must be that of the ray the
// reference integrated.
struct RayInShell {
  bool enters = true;
  double altitude_m = 0, mu = 0, length_m = 0;
};
RayInShell ray_in_shell(const atmosphere::Atmosphere& a, double h, double mu, bool hits_ground) {
  const double R = a.bottom_radius_m, H = a.thickness_m();
  RayInShell out;
  h = std::max(h, 0.0);
  if (h > H) {
    const double t_in = d::skylut_distance_to_top_from_outside(R, H, h, mu);
    if (t_in < 0) {
      out.enters = false;
      return out;
    }
    const double r_in = d::skylut_radius_along_ray(R, h, mu, t_in);
    mu = d::skylut_zenith_cosine_along_ray(R + h, mu, 1.0, t_in, r_in);
    h = H;
  }
  out.altitude_m = h;
  out.mu = mu;
  out.length_m = hits_ground ? d::skylut_distance_to_ground(R, h, mu) : d::skylut_distance_to_top(R, H, h, mu);
  return out;
}

TEST_P(StressReference, InvariantsAtGeometryExtremes) {
  const ParameterSet set = parameter_set(GetParam());
  const atmosphere::Atmosphere& a = set.atmosphere;
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{kTolerance});
  const std::vector<Case> grid = stress_grid(a);
  std::vector<reference::Geometry> geometries;
  for (const Case& c : grid) geometries.push_back(c.geometry);
  const std::vector<reference::SkySample> samples = reference::evaluate_batch(ref, geometries);

  std::size_t checks = 0, along_ray = 0, not_converged = 0;
  double worst_increase = 0.0, worst_end = 0.0;
  std::map<std::string, const reference::SkySample*> by_what;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Case& c = grid[i];
    const reference::SkySample& s = samples[i];
    by_what[c.what] = &s;
    SCOPED_TRACE(set.name + ": " + c.what);
    // Finite everywhere, T in [0, 1], radiance >= 0: exact (no tolerance: these hold for
    // every value the integrator can return).
    ASSERT_TRUE(finite3(s.transmittance) && finite3(s.rayleigh) && finite3(s.mie) && finite3(s.radiance));
    ASSERT_TRUE(std::isfinite(s.error_estimate) && s.error_estimate >= 0.0);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_GE(s.transmittance[ch], 0.0);
      EXPECT_LE(s.transmittance[ch], 1.0);
      EXPECT_GE(s.rayleigh[ch], 0.0);
      EXPECT_GE(s.mie[ch], 0.0);
      EXPECT_EQ(s.radiance[ch], s.rayleigh[ch] + s.mie[ch]);
      checks += 6;
    }
    // A converged result meets its tolerance (docs/reference.md "Error estimate and budget").
    if (s.converged) {
      EXPECT_LE(s.error_estimate, kTolerance);
    } else {
      ++not_converged;
    }
    EXPECT_EQ(s.altitude_clamped, c.geometry.altitude_m < 0.0);
    if (s.misses_atmosphere) {
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_EQ(s.transmittance[ch], 1.0);
        EXPECT_EQ(s.radiance[ch], 0.0);
      }
    }
    if (!a.rayleigh.present && !a.mie.present)
      for (int ch = 0; ch < 3; ++ch) {  // vacuum: nothing to extinguish or scatter, exactly
        EXPECT_EQ(s.transmittance[ch], 1.0);
        EXPECT_EQ(s.radiance[ch], 0.0);
      }

    // Transmittance from the camera to points along its ray is non-increasing and ends at the
    // ray's transmittance. Each value is integrated to a relative error <= the tolerance
    // (kInnerShare of it per column density, docs/reference.md), so two of them may be out of
    // order by at most 2 x tolerance relative; likewise the end point against evaluate().
    const RayInShell ray = ray_in_shell(a, c.geometry.altitude_m, c.mu(), s.hits_ground);
    EXPECT_EQ(!ray.enters, s.misses_atmosphere);
    if (!ray.enters || ray.length_m <= 0.0) continue;
    atmosphere::Rgb previous{1, 1, 1};
    for (int k = 1; k <= 8; ++k) {
      const atmosphere::Rgb t = ref.transmittance(ray.altitude_m, ray.mu, ray.length_m * k / 8.0);
      for (int ch = 0; ch < 3; ++ch) {
        ASSERT_TRUE(std::isfinite(t[ch]));
        EXPECT_GE(t[ch], 0.0);
        worst_increase = std::max(worst_increase, (t[ch] - previous[ch]) / std::max(previous[ch], 1e-300));
        EXPECT_LE(t[ch], previous[ch] * (1.0 + 2.0 * kTolerance)) << "k=" << k << " channel " << ch;
        if (k == 8 && s.transmittance[ch] > 0.0) {
          const double e = std::abs(t[ch] - s.transmittance[ch]) / s.transmittance[ch];
          worst_end = std::max(worst_end, e);
          EXPECT_LE(e, 2.0 * kTolerance) << "channel " << ch;
        }
        ++checks;
      }
      previous = t;
    }
    ++along_ray;
  }

  // Outside the domain: a camera below the ground is the camera on it (bit for bit), and the
  // straight-down ray from 10 planet radii is the straight-down ray from the top (the same ray
  // in the shell: within both error estimates).
  for (const Case& c : grid) {
    if (c.geometry.altitude_m >= 0.0) continue;
    std::string on_ground = c.what;
    on_ground.replace(0, on_ground.find(' '), "h=0");
    ASSERT_TRUE(by_what.count(on_ground)) << on_ground;
    EXPECT_EQ(max_rel_diff(*by_what[c.what], *by_what[on_ground]), 0.0) << c.what;
    ++checks;
  }
  for (const auto& [what, s] : by_what) {
    // (Not the sun on the camera's own horizon: that sun differs between the two altitudes.)
    if (what.rfind("h=10R view=down ", 0) != 0 || what.find("local-horizon") != std::string::npos) continue;
    const std::string at_top = "h=H" + what.substr(5);
    ASSERT_TRUE(by_what.count(at_top)) << at_top;
    const reference::SkySample& top = *by_what[at_top];
    EXPECT_LE(max_rel_diff(*s, top), s->error_estimate + top.error_estimate + 1e-12) << what;
    ++checks;
  }
  std::printf("%s: %zu geometries (%zu with 8 points along the ray), %zu checks; %zu not converged; "
              "largest transmittance increase along a ray %.2e (bound %.0e), end-point difference %.2e\n",
              set.name.c_str(), grid.size(), along_ray, checks, not_converged, worst_increase,
              2 * kTolerance, worst_end);
}

INSTANTIATE_TEST_SUITE_P(Sets, StressReference, ::testing::ValuesIn(parameter_set_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
