// Sky irradiance (docs/glsl_api.md "Sky irradiance"): the hemisphere quadrature against closed
// forms first (its weights integrate cos theta and the first moments exactly), then the CPU
// sampler's sky_irradiance on the default tables against the reference's converged rule.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "skylut/generator/generator.hpp"
#include "skylut/reference/sky_irradiance.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut_math/hemisphere_nodes.hpp"

namespace {
using namespace skylut;
constexpr double kDeg = std::numbers::pi / 180.0;

std::array<double, 3> direction(double zenith_deg, double azimuth_deg) {
  return {std::sin(zenith_deg * kDeg) * std::cos(azimuth_deg * kDeg),
          std::sin(zenith_deg * kDeg) * std::sin(azimuth_deg * kDeg), std::cos(zenith_deg * kDeg)};
}
double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Fejer's first rule with n nodes integrates polynomials of degree n - 1 exactly on [0, 1].
TEST(HemisphereQuadrature, FejerRuleIsExactForPolynomialsBelowItsNodeCount) {
  for (int n : {1, 2, 3, 8, 17, 64})
    for (int p = 0; p < n; ++p) {
      double sum = 0;
      for (int k = 0; k < n; ++k)
        sum += shared_math::f64::skylut_fejer_weight(k, n) * std::pow(shared_math::f64::skylut_fejer_node(k, n), p);
      // Rounding of n terms of size <= 1: 1e-13 covers n = 64 with room.
      EXPECT_NEAR(sum, 1.0 / (p + 1), 1e-13) << "n " << n << " p " << p;
    }
}

// For every normal and horizon: the nodes lie in the normal's hemisphere, and the rule
// integrates w . n (integral pi) and the first moments, integral (w . a)(w . n) =
// (2 pi / 3) (a . n), to its own error. Facing up, down or sideways every piece's integrand is
// smooth: spectral convergence (measured 5.2e-7 at 8 x 16, rounding at 16 x 32). An oblique
// normal's rows end their arcs at mu = +-n_h, where a row's integral has a (mu* - mu)^(3/2)
// branch: algebraic convergence, measured as n^-5 (8.6e-6 at 8 x 16, 2.6e-7 at 16 x 32,
// 7.9e-9 at 32 x 64). Bounds 2e-5 and 1e-6.
TEST(HemisphereQuadrature, NodesIntegrateCosineAndFirstMomentsToTheRulesAccuracy) {
  for (auto [rule, bound] : {std::pair{8, 2e-5}, {16, 1e-6}})
  for (double nz : {0.0, 30.0, 90.0, 135.0, 180.0})
    for (double na : {0.0, 70.0, 180.0})
        for (double horizon_mu : {0.0, -0.05}) {
          const auto n = direction(nz, na);
          const auto nodes = shared_math::irradiance_nodes(nz, na, rule, 2 * rule, horizon_mu);
          // 2 rule nodes on each of `rule` rows per piece, 1 to 4 pieces (one facing up).
          const std::size_t lines = 2u * rule * rule;
          ASSERT_GE(nodes.size(), lines);
          ASSERT_LE(nodes.size(), 4u * lines);
          if (nz == 0.0) {
            EXPECT_EQ(nodes.size(), lines);  // facing up: it never sees the horizon
          }
          double sum = 0;
          std::array<double, 3> moment{};
          for (const auto& node : nodes) {
            const auto w = direction(node.view_zenith_deg, node.azimuth_deg);
            EXPECT_GE(dot(w, n), -1e-12);  // rounding of a node near the normal's horizon
            sum += node.weight_sr;
            for (int i = 0; i < 3; ++i) moment[i] += node.weight_sr * w[i];
          }
          EXPECT_NEAR(sum, std::numbers::pi, bound);
          for (int i = 0; i < 3; ++i) EXPECT_NEAR(moment[i], 2.0 * std::numbers::pi / 3.0 * n[i], bound);
        }
}

TEST(HemisphereQuadrature, RefusesEmptyRules) {
  EXPECT_THROW(shared_math::irradiance_nodes(0, 0, 0, 16), std::invalid_argument);
  EXPECT_THROW(shared_math::irradiance_nodes(0, 0, 8, 0), std::invalid_argument);
}

struct Surface {
  double altitude_m, sun_zenith_deg, normal_zenith_deg, normal_azimuth_deg;
};

// The default earth tables on the CPU sampler (baked once per process), or why there are none.
struct DefaultTables {
  std::optional<runtime_cpp::CpuSampler> sampler;
  std::string skip;
};
const DefaultTables& default_tables() {
  static const DefaultTables t = [] {
    DefaultTables x;
    const atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
    try {
      generator::BakedTables baked = generator::OpenClGenerator().bake(a, generator::BakeOptions{});
      x.sampler.emplace(a, std::move(baked.transmittance), std::move(baked.scattering));
    } catch (const generator::GeneratorError& e) {
      x.skip = std::string("no OpenCL device to bake the tables: ") + e.what();
    }
    return x;
  }();
  return t;
}

// The default rule (16 x 32) on the default tables against the reference's converged rule, on
// surfaces facing up (the ground's light) and tilted 60 deg towards the sun on the ground.
// Measured (2026-12-25): the sampler within 1.8e-3 of the reference, of which the rule
// itself is at most 3.0e-4: the rest is the tables' radiance error, whose fixed-set p99 is
// 0.47 %. Bounds: 5e-3 for the sampler
// (below that p99: a cosine-weighted mean of rays), 1e-3 for the rule. The reference's own
// estimate is at most 1.2e-4 there (tolerance 1e-4 between refinements, 1e-6 per ray).
TEST(SkyIrradiance, CpuSamplerOnTheDefaultTablesAgainstTheReference) {
  const DefaultTables& t = default_tables();
  if (!t.sampler) GTEST_SKIP() << t.skip;
  const atmosphere::Atmosphere& a = t.sampler->atmosphere();
  const runtime_cpp::CpuSampler& sampler = *t.sampler;
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-6});
  std::vector<Surface> surfaces;
  for (double h : {0.0, 10000.0})
    for (double sz : {0.0, 75.0, 89.0}) surfaces.push_back({h, sz, 0.0, 0.0});
  surfaces.push_back({0.0, 0.0, 60.0, 0.0});
  surfaces.push_back({0.0, 75.0, 60.0, 0.0});
  surfaces.push_back({0.0, 0.0, 90.0, 180.0});     // a wall on the ground, away from the sun
  surfaces.push_back({0.0, 75.0, 90.0, 180.0});
  surfaces.push_back({1500.0, 60.0, 50.0, 30.0});  // oblique: three pieces
  surfaces.push_back({1500.0, 30.0, 150.0, 0.0});  // facing down
  double worst = 0, worst_rule = 0;
  for (const Surface& s : surfaces) {
    SCOPED_TRACE("h " + std::to_string(s.altitude_m) + " sun " + std::to_string(s.sun_zenith_deg) + " normal " +
                 std::to_string(s.normal_zenith_deg));
    const reference::SurfaceGeometry g{s.altitude_m, s.sun_zenith_deg, s.normal_zenith_deg, s.normal_azimuth_deg};
    const auto want = reference::sky_irradiance(ref, g);
    EXPECT_TRUE(want.converged);
    EXPECT_LT(want.error_estimate, 2e-4);
    const auto got = sampler.sky_irradiance(s.altitude_m, s.sun_zenith_deg, s.normal_zenith_deg, s.normal_azimuth_deg);
    const auto rule = reference::sky_irradiance_at_rule(ref, g, SKYLUT_IRRADIANCE_ZENITH_NODES,
                                                        SKYLUT_IRRADIANCE_AZIMUTH_NODES);
    const auto sun = sampler.sun_irradiance(s.altitude_m, s.sun_zenith_deg, s.normal_zenith_deg, s.normal_azimuth_deg);
    for (int c = 0; c < 3; ++c) {
      const double e = std::abs(got[c] - want.irradiance[c]) / want.irradiance[c];
      const double q = std::abs(rule[c] - want.irradiance[c]) / want.irradiance[c];
      EXPECT_LT(e, 5e-3) << "channel " << c;
      EXPECT_LT(q, 1e-3) << "channel " << c;
      // Direct sun: the transmittance table's error (max 1e-3 on the fixed set at float inputs).
      EXPECT_NEAR(sun[c], want.sun_irradiance[c], 1e-3 * a.solar_irradiance[c] + 1e-12);
      worst = std::max(worst, e);
      worst_rule = std::max(worst_rule, q);
    }
  }
  std::printf("sky irradiance against the reference, %zu surfaces: sampler max %.2e, the rule alone %.2e\n",
              surfaces.size(), worst, worst_rule);
}

// With the sun below the horizon the sky's light comes from the twilight march (docs/accuracy.md
// "Twilight") in every node that needs it. Measured (2026-12-22) facing up on the ground: 1.5e-4
// (sun 90), 3.8e-3 (92), 1.2e-3 (95), 1.2e-3 (98), 2.6e-3 (100 deg); bound 1e-2, below the
// march's per-ray maximum of 1.5 % on the twilight set (a weighted mean of such rays).
TEST(SkyIrradiance, CpuSamplerInTwilightAgainstTheReference) {
  const DefaultTables& t = default_tables();
  if (!t.sampler) GTEST_SKIP() << t.skip;
  const atmosphere::Atmosphere& a = t.sampler->atmosphere();
  const runtime_cpp::CpuSampler& sampler = *t.sampler;
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-6});
  double worst = 0;
  for (double sz : {90.0, 92.0, 95.0, 98.0, 100.0}) {
    const auto want = reference::sky_irradiance(ref, {0.0, sz, 0.0, 0.0});
    EXPECT_TRUE(want.converged);
    const auto got = sampler.sky_irradiance(0.0, sz, 0.0, 0.0);
    for (int c = 0; c < 3; ++c) {
      const double e = std::abs(got[c] - want.irradiance[c]) / want.irradiance[c];
      EXPECT_LT(e, 1e-2) << "sun " << sz << " channel " << c;
      worst = std::max(worst, e);
    }
  }
  std::printf("sky irradiance in twilight (sun 90-100 deg), facing up on the ground: sampler max %.2e\n", worst);
}

}  // namespace
