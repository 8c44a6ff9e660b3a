// The twilight march (shared_math/skylut_math/lit_march.glsl, CpuSampler::view_ray_scattering):
// its weight's limits, and the default earth tables sampled with it against the reference on
// the twilight focus (sun zenith 85-100 deg, views near the horizon), where the tables alone
// miss the planet's shadow (docs/accuracy.md "Twilight").
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
namespace sm = shared_math::f32;

constexpr float kR = 6360000.0f, kH = 100000.0f;

float weight(float h, float mu, float mu_s, float nu) {
  const bool ground = sm::skylut_ray_hits_ground(kR, h, mu);
  return sm::skylut_lit_march_weight(kR, h, mu, mu_s, nu, sm::skylut_distance_to_end(kR, kH, h, mu, ground), ground);
}

// Noon: no march. A camera in the planet's shadow looking at the sky: always. Between, the
// weight falls continuously from 1 to 0 as the sun rises through the band's edge.
TEST(TwilightMarch, WeightIsOneInTheShadowZeroAtNoonAndContinuousBetween) {
  EXPECT_EQ(weight(10.0f, 0.5f, 1.0f, 0.5f), 0.0f);
  EXPECT_EQ(weight(10.0f, 0.5f, -0.2f, -0.1f), 1.0f);
  // The sun straight ahead, rising: the camera's margin mu_s - horizon grows through
  // [band - blend, band] = [0.08, 0.1].
  float previous = 1.0f;
  int partial = 0;
  for (float mu_s = 0.0f; mu_s <= 0.2f; mu_s += 1e-4f) {
    const float w = weight(1.0f, 0.3f, mu_s, std::cos(std::acos(0.3f) - std::acos(mu_s)));
    EXPECT_LE(w, previous + 1e-6f) << mu_s;               // never rises again
    EXPECT_LE(std::abs(w - previous), 0.02f) << mu_s;      // smoothstep: at most 1.5 x 1e-4 / 0.02
    partial += w > 0.0f && w < 1.0f ? 1 : 0;
    previous = w;
  }
  EXPECT_EQ(previous, 0.0f);
  EXPECT_GT(partial, 100);  // the blend spans ~200 steps of 1e-4
}

// The 8-point Gauss-Legendre rule integrates polynomials to degree 15 exactly: x^14 on [-1, 1]
// is 2/15, and the weights sum to 2.
TEST(TwilightMarch, GaussLegendreRuleIsExactToDegreeFifteen) {
  double sum_w = 0.0, sum_x14 = 0.0;
  for (int i = 0; i < 8; ++i) {
    const double x = shared_math::f64::skylut_gl8_node(i), w = shared_math::f64::skylut_gl8_weight(i);
    sum_w += w;
    sum_x14 += w * std::pow(x, 14);
  }
  EXPECT_NEAR(sum_w, 2.0, 1e-15);
  EXPECT_NEAR(sum_x14, 2.0 / 15.0, 1e-15);
}

// The default earth tables on 1000 twilight-focus geometries, against the reference at
// tolerance 1e-6 (its error estimate far below these errors), floored relative radiance error
// (1e-4 x noon). Measured on 10,000 geometries (skylut accuracy --focus twilight): p99 0.50 %,
// max 1.47 % (tables alone: p99 7.5 %, max 640 %). Bounds: p99 1 %, max 3 %.
TEST(TwilightMarch, DefaultTablesMeetTheTwilightTargets) {
  const atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
  generator::BakedTables baked;
  try {
    baked = generator::OpenClGenerator().bake(a, generator::BakeOptions{});
  } catch (const generator::GeneratorError& e) {
    GTEST_SKIP() << "no OpenCL device to bake the tables: " << e.what();
  }
  const runtime_cpp::CpuSampler sampler(a, std::move(baked.transmittance), std::move(baked.scattering));
  const auto set = reference::focus_geometry_set(reference::GeometryFocus::twilight, a.bottom_radius_m, 0.0,
                                                 a.thickness_m(), 0.0, 120.0, 1000, 20261222);
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-6});
  const auto want = reference::evaluate_batch(ref, set);
  const atmosphere::Rgb floor = accuracy::noon_floor(ref.evaluate(reference::Geometry{0, 0, 0, 0}).radiance);
  accuracy::ErrorAccumulator e;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const reference::Geometry& g = set[i];
    const auto s = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    e.add(accuracy::floored_error(s.radiance, want[i].radiance, floor), g, i);
  }
  const accuracy::ErrorStatistics st = e.statistics();
  std::printf("twilight focus, %zu geometries: median %.3g p99 %.3g max %.3g\n", st.count, st.median, st.p99, st.max);
  EXPECT_EQ(st.non_finite, 0u);
  EXPECT_LE(st.p99, 0.01);
  EXPECT_LE(st.max, 0.03);
}

}  // namespace
