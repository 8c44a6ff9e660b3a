// Forward and inverse table mappings (shared_math/skylut_math/mapping.glsl), tested in pairs:
// inverse(forward(x)) == x at texel centres and at the axis boundaries, in double and float.
#include <cmath>

#include <gtest/gtest.h>

#include "skylut_math/shared_math.hpp"

namespace {
namespace d = skylut::shared_f64;
namespace f = skylut::shared_f32;

constexpr double kR = 6360e3, kH = 100e3;  // earth preset
const double kAltitudes[] = {0.0, 1e-3, 1.0, 100.0, 1500.0, 12e3, 50e3, 99.9e3, kH};

// Unit coordinates of the centres of an n-texel axis plus the exact boundaries.
std::vector<double> unit_points(int n) {
  std::vector<double> xs;
  for (int i = 0; i < n; ++i) xs.push_back(double(i) / (n - 1));
  xs.push_back(0.25 / n);
  xs.push_back(1.0 - 0.25 / n);
  return xs;
}

TEST(Mapping, TexelCentreCoordinatePair) {
  for (int n : {2, 8, 32, 256}) {
    for (int i = 0; i < n; ++i) {
      const double u = d::skylut_tc_from_unit(double(i) / (n - 1), n);
      EXPECT_NEAR(u, (i + 0.5) / n, 1e-15) << "texel " << i << " of " << n;
      EXPECT_NEAR(d::skylut_unit_from_tc(u, n), double(i) / (n - 1), 1e-14);
    }
  }
}

TEST(Mapping, AltitudeAxisPair) {
  for (double h : kAltitudes) {
    const double x = d::skylut_x_r(kR, kH, h);
    EXPECT_NEAR(d::skylut_altitude_from_x_r(kR, kH, x), h, 1e-9 * (1.0 + h)) << h;
  }
  EXPECT_EQ(d::skylut_x_r(kR, kH, 0.0), 0.0);
  EXPECT_NEAR(d::skylut_x_r(kR, kH, kH), 1.0, 1e-15);
  // Float keeps the altitude near the ground (field notes: a float radius resolves ~0.5 m).
  EXPECT_NEAR(f::skylut_altitude_from_x_r(float(kR), float(kH), f::skylut_x_r(float(kR), float(kH), 1.0f)),
              1.0f, 1e-4f);
}

TEST(Mapping, SkyViewAxisPair) {
  for (double h : kAltitudes) {
    for (double x : unit_points(64)) {
      const double mu = d::skylut_mu_sky_from_x(kR, kH, h, x);
      // x = 1 is the horizon itself, where rounding may land either side: that is why the
      // ground flag travels with the texel instead of being recomputed from mu.
      if (x < 1.0) {
        EXPECT_FALSE(d::skylut_ray_hits_ground(kR, h, mu)) << h << " " << x;
      }
      EXPECT_NEAR(d::skylut_x_mu_sky(kR, kH, h, mu), x, 1e-9) << "h " << h << " x " << x;
    }
    EXPECT_DOUBLE_EQ(d::skylut_mu_sky_from_x(kR, kH, h, 0.0), 1.0);  // zenith
    if (h > 0.0) {  // x = 1 is the horizon
      EXPECT_NEAR(d::skylut_mu_sky_from_x(kR, kH, h, 1.0), d::skylut_horizon_mu(kR, h), 1e-12);
    }
  }
}

TEST(Mapping, GroundViewAxisPair) {
  for (double h : kAltitudes) {
    if (h == 0.0) continue;  // degenerate half: every ground ray from h = 0 has length 0
    for (double x : unit_points(64)) {
      const double mu = d::skylut_mu_ground_from_x(kR, h, x);
      if (x > 0.0) {
        EXPECT_TRUE(d::skylut_ray_hits_ground(kR, h, mu)) << h << " " << x;
      }
      EXPECT_NEAR(d::skylut_x_mu_ground(kR, h, mu), x, 2e-8) << "h " << h << " x " << x;
    }
    EXPECT_NEAR(d::skylut_mu_ground_from_x(kR, h, 1.0), -1.0, 1e-14);  // nadir
    EXPECT_NEAR(d::skylut_mu_ground_from_x(kR, h, 0.0), d::skylut_horizon_mu(kR, h), 1e-12);
  }
  EXPECT_EQ(d::skylut_x_mu_ground(kR, 0.0, -0.5), 0.0);
}

// The seam: the last sky texel and the first ground texel are both the horizon, rays just
// above and below it map into their own half, and the halves never share a coordinate.
TEST(Mapping, SeamSitsOnTheHorizon) {
  const int size_mu = 128, half = size_mu / 2;
  for (double h : kAltitudes) {
    if (h == 0.0) continue;
    const double mu_h = d::skylut_horizon_mu(kR, h);
    const double sky_last = d::skylut_mu_sky_from_x(kR, kH, h, 1.0);
    const double ground_first = d::skylut_mu_ground_from_x(kR, h, 0.0);
    EXPECT_NEAR(sky_last, mu_h, 1e-12);
    EXPECT_NEAR(ground_first, mu_h, 1e-12);
    for (double eps : {1e-2, 1e-3, 1e-6}) {
      const double above = mu_h + eps, below = mu_h - eps;
      ASSERT_FALSE(d::skylut_ray_hits_ground(kR, h, above));
      ASSERT_TRUE(d::skylut_ray_hits_ground(kR, h, below));
      const double v_sky = d::skylut_v_mu(d::skylut_x_mu_sky(kR, kH, h, above), size_mu, false);
      const double v_gnd = d::skylut_v_mu(d::skylut_x_mu_ground(kR, h, below), size_mu, true);
      EXPECT_LE(v_sky, (half - 0.5) / size_mu + 1e-12);   // at most the last sky texel centre
      EXPECT_GE(v_gnd, (half + 0.5) / size_mu - 1e-12);   // at least the first ground centre
    }
  }
}

TEST(Mapping, SunZenithAxisPair) {
  for (double mu_s_min : {-0.5, -0.2, -0.9}) {
    for (double x : unit_points(32)) {
      const double mu_s = d::skylut_mu_s_from_x(kR, kH, x, mu_s_min);
      EXPECT_NEAR(d::skylut_x_mu_s(kR, kH, mu_s, mu_s_min), x, 1e-9) << x;
    }
    EXPECT_NEAR(d::skylut_mu_s_from_x(kR, kH, 0.0, mu_s_min), mu_s_min, 1e-12);
    EXPECT_NEAR(d::skylut_mu_s_from_x(kR, kH, 1.0, mu_s_min), 1.0, 1e-12);
    EXPECT_EQ(d::skylut_x_mu_s(kR, kH, -1.0, mu_s_min), 0.0);  // below the range: clamped
  }
}

TEST(Mapping, ViewSunAxisAndClamp) {
  EXPECT_DOUBLE_EQ(d::skylut_nu_from_index(0, 8), -1.0);
  EXPECT_DOUBLE_EQ(d::skylut_nu_from_index(7, 8), 1.0);
  // Looking at the zenith with the sun at 60 deg: nu can only be cos 60 deg.
  EXPECT_NEAR(d::skylut_clamp_nu(-1.0, 1.0, 0.5), 0.5, 1e-15);
  EXPECT_NEAR(d::skylut_clamp_nu(1.0, 1.0, 0.5), 0.5, 1e-15);
  // Horizontal view, sun at the horizon: every nu in [-1, 1] is possible.
  EXPECT_DOUBLE_EQ(d::skylut_clamp_nu(-1.0, 0.0, 0.0), -1.0);
}

// Float32 (what the kernels and shaders compute) agrees with double on the forward maps. The
// sky axis is warped, x' = 1 - sqrt(1 - x), to put texels at the horizon; before the warp the
// float error is a few ulps (measured worst 1.8e-7, bound 2e-6); the warp's sqrt turns an error
// e at the horizon into sqrt(e) (<= 1e-3 of the unit range, a fraction of one texel).
TEST(Mapping, Float32ForwardMatchesDouble) {
  auto unwarp = [](double x) { return 1.0 - (1.0 - x) * (1.0 - x); };
  for (double h : kAltitudes) {
    for (double x : unit_points(16)) {
      const double mu = d::skylut_mu_sky_from_x(kR, kH, h, x);
      const double got = f::skylut_x_mu_sky(float(kR), float(kH), float(h), float(mu));
      const double want = d::skylut_x_mu_sky(kR, kH, h, double(float(mu)));
      EXPECT_NEAR(unwarp(got), unwarp(want), 2e-6) << h << " " << x;
      EXPECT_NEAR(got, want, 1e-3) << h << " " << x;
    }
  }
}

}  // namespace
