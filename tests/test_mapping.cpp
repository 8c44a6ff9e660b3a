// Forward and inverse table mappings (shared_math/skylut_math/mapping.glsl), tested in pairs:
// inverse(forward(x)) == x at texel centres and at the axis boundaries, in double and float.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "skylut_math/shared_math.hpp"

namespace {
namespace d = skylut::shared_math::f64;
namespace f = skylut::shared_math::f32;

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
  // Float keeps the altitude near the ground (a float radius of 6.4e6 m resolves ~0.5 m).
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

// The multiple component's sky half (mapping version 4): the same round trip and end points as
// the tables' sky half, the same d-based x_lin, and near the zenith uniform in the zenith angle
// (x_lin grows as its square there, and x ~ sqrt(x_lin) / 2).
TEST(Mapping, MultipleSkyViewAxisPair) {
  for (double h : kAltitudes) {
    for (double x : unit_points(64)) {
      const double mu = d::skylut_mu_sky_multiple_from_x(kR, kH, h, x);
      if (x < 1.0) {
        EXPECT_FALSE(d::skylut_ray_hits_ground(kR, h, mu)) << h << " " << x;
      }
      // Measured worst |x' - x| 7e-15 (x_lin 3e-16) in double; bound 1e-9 as the other axes.
      EXPECT_NEAR(d::skylut_x_mu_sky_multiple(kR, kH, h, mu), x, 1e-9) << "h " << h << " x " << x;
      // Both axes measure the same ray by its distance to the top: x_lin agrees.
      const double x_lin = d::skylut_sky_x_lin(kR, kH, h, mu);
      const double s = 1.0 - (1.0 - x) * (1.0 - x);
      EXPECT_NEAR(x_lin, s * s, 1e-9) << "h " << h << " x " << x;
    }
    EXPECT_DOUBLE_EQ(d::skylut_mu_sky_multiple_from_x(kR, kH, h, 0.0), 1.0);  // zenith
    if (h > 0.0) {  // x = 1 is the horizon, the seam of both axes
      EXPECT_NEAR(d::skylut_mu_sky_multiple_from_x(kR, kH, h, 1.0), d::skylut_horizon_mu(kR, h), 1e-12);
    }
    // Uniform in angle near the zenith: doubling a small x doubles the zenith angle, where the
    // tables' sky half multiplies it by sqrt(2) (Taylor expansions of d(theta) at the zenith;
    // measured 1.99863-1.99890 and 1.41417-1.41420 at x = 1e-3 / 2e-3 and 1e-6 / 2e-6 from the
    // ground to 50 km; bound 0.01). Near the top the small-angle regime shrinks to nothing (at
    // the top every upward ray has d = 0), so those altitudes are left out.
    if (h <= 50e3) {
      const double theta_1 = std::acos(d::skylut_mu_sky_multiple_from_x(kR, kH, h, 1e-3));
      const double theta_2 = std::acos(d::skylut_mu_sky_multiple_from_x(kR, kH, h, 2e-3));
      EXPECT_NEAR(theta_2 / theta_1, 2.0, 0.01) << h;
      const double single_1 = std::acos(d::skylut_mu_sky_from_x(kR, kH, h, 1e-6));
      const double single_2 = std::acos(d::skylut_mu_sky_from_x(kR, kH, h, 2e-6));
      EXPECT_NEAR(single_2 / single_1, std::sqrt(2.0), 0.01) << h;
    }
  }
  // An 80-texel view axis (40 sky texels): the first texel after the zenith lies at
  // 13.1 deg on the ground for the multiple component and 49.5 deg for the other tables
  // (from the inverses; docs/lut_format.md "Multiple scattering").
  const double x1 = 1.0 / 39.0, deg = 180.0 / 3.141592653589793;
  EXPECT_NEAR(std::acos(d::skylut_mu_sky_multiple_from_x(kR, kH, 0.0, x1)) * deg, 13.14, 0.01);
  EXPECT_NEAR(std::acos(d::skylut_mu_sky_from_x(kR, kH, 0.0, x1)) * deg, 49.46, 0.01);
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

// The multiple component's ground half (mapping version 4): the ground half's x warped as
// y = 1 - sqrt(1 - x), the same end points (horizon at 0, nadir at 1), uniform in the angle
// from the nadir near it (the ground half's 1 - x grows as its square there).
TEST(Mapping, MultipleGroundViewAxisPair) {
  for (double h : kAltitudes) {
    if (h == 0.0) continue;  // degenerate half, as above
    for (double y : unit_points(64)) {
      const double mu = d::skylut_mu_ground_multiple_from_x(kR, h, y);
      if (y > 0.0) {
        EXPECT_TRUE(d::skylut_ray_hits_ground(kR, h, mu)) << h << " " << y;
      }
      // Measured worst |y' - y| 7.5e-9 (at the horizon from 100 m), |x' - x| 1.5e-8; bounds
      // 5e-8 and the ground half's own 2e-8.
      EXPECT_NEAR(d::skylut_x_mu_ground_multiple(kR, h, mu), y, 5e-8) << "h " << h << " y " << y;
      const double x = 1.0 - (1.0 - y) * (1.0 - y);
      EXPECT_NEAR(d::skylut_x_mu_ground(kR, h, mu), x, 2e-8) << "h " << h << " y " << y;
    }
    EXPECT_NEAR(d::skylut_mu_ground_multiple_from_x(kR, h, 1.0), -1.0, 1e-14);  // nadir
    EXPECT_NEAR(d::skylut_mu_ground_multiple_from_x(kR, h, 0.0), d::skylut_horizon_mu(kR, h), 1e-12);
    // Uniform in the angle from the nadir near it: halving 1 - y halves the angle (measured
    // ratios 0.500007-0.502216 at 1 - y = 2e-3 / 1e-3 from 1 m to the top; bound 0.01).
    if (h >= 1.0) {
      const double a_2 = std::acos(-d::skylut_mu_ground_multiple_from_x(kR, h, 1.0 - 2e-3));
      const double a_1 = std::acos(-d::skylut_mu_ground_multiple_from_x(kR, h, 1.0 - 1e-3));
      EXPECT_NEAR(a_1 / a_2, 0.5, 0.01) << h;
    }
  }
  // An 80-texel axis (40 ground texels) from 3 km: the texel before the nadir lies
  // 16.3 deg from it for the multiple component and 67.7 deg for the other tables (from the
  // inverses; docs/lut_format.md "Multiple scattering").
  const double y1 = 38.0 / 39.0, deg = 180.0 / 3.141592653589793;
  EXPECT_NEAR(std::acos(-d::skylut_mu_ground_multiple_from_x(kR, 3000.0, y1)) * deg, 16.35, 0.01);
  EXPECT_NEAR(std::acos(-d::skylut_mu_ground_from_x(kR, 3000.0, y1)) * deg, 67.75, 0.01);
  // h = 0: the ground half's limit directions (skylut_mu_ground_from_x), the nadir at y = 1.
  EXPECT_EQ(d::skylut_mu_ground_multiple_from_x(kR, 0.0, 1.0), -1.0);
  EXPECT_EQ(d::skylut_mu_ground_multiple_from_x(kR, 0.0, 0.5), -1e-9);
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

// Sun axis (mapping version 2): relative to each altitude's horizon. Round trip at texel
// centres and boundaries (measured worst |x' - x| 3e-13 in double; bound 1e-9 as the other
// axes), x = 0 exactly the local horizon, x = 1 the zenith, suns below the horizon clamped.
TEST(Mapping, SunZenithAxisPair) {
  for (double h : kAltitudes) {
    const double mu_h = d::skylut_horizon_mu(kR, h);
    for (double x : unit_points(40)) {
      const double mu_s = d::skylut_mu_s_from_x(kR, kH, h, x);
      EXPECT_GE(mu_s, mu_h) << h << " " << x;
      EXPECT_NEAR(d::skylut_x_mu_s(kR, kH, h, mu_s), x, 1e-9) << "h " << h << " x " << x;
    }
    EXPECT_NEAR(d::skylut_mu_s_from_x(kR, kH, h, 0.0), mu_h, 1e-15) << h;
    EXPECT_NEAR(d::skylut_mu_s_from_x(kR, kH, h, 1.0), 1.0, 1e-15) << h;
    EXPECT_EQ(d::skylut_x_mu_s(kR, kH, h, -1.0), 0.0);  // below the horizon: clamped
    EXPECT_EQ(d::skylut_x_mu_s(kR, kH, h, mu_h - 1e-3), 0.0);
    EXPECT_GT(d::skylut_x_mu_s(kR, kH, h, mu_h + 1e-6), 0.0);
  }
  // The lowest sun stored anywhere is the top's horizon (cos 100.09 deg on earth).
  EXPECT_NEAR(d::skylut_mu_s_min(kR, kH), -std::sqrt(kH * (2 * kR + kH)) / (kR + kH), 1e-15);
  EXPECT_NEAR(std::acos(d::skylut_mu_s_min(kR, kH)) * 180 / 3.141592653589793, 100.09, 0.01);
}

// The multiple component's sun axis (docs/lut_format.md "Multiple scattering"): uniform in mu_s
// over [lo, hi], below every altitude's horizon too; a fixed sun (lo == hi) has x = 0.
TEST(Mapping, MultipleScatteringSunAxisPair) {
  const double lo = std::cos(110.0 * 3.141592653589793 / 180.0), hi = 1.0;
  for (double x : unit_points(40)) {
    const double mu_s = d::skylut_mu_s_multiple_from_x(x, lo, hi);
    EXPECT_NEAR(d::skylut_x_mu_s_multiple(mu_s, lo, hi), x, 1e-15) << x;
    const float mf = f::skylut_mu_s_multiple_from_x(float(x), float(lo), float(hi));
    EXPECT_NEAR(f::skylut_x_mu_s_multiple(mf, float(lo), float(hi)), float(x), 2e-7f) << x;
  }
  EXPECT_EQ(d::skylut_mu_s_multiple_from_x(0.0, lo, hi), lo);
  EXPECT_EQ(d::skylut_mu_s_multiple_from_x(1.0, lo, hi), hi);
  EXPECT_EQ(d::skylut_x_mu_s_multiple(-1.0, lo, hi), 0.0);  // below 110 deg: clamped
  // The sun 5 deg below the horizon of the ground and of 5 km: inside the axis (the
  // single-scattering axis clamps both to its first texel).
  EXPECT_GT(d::skylut_x_mu_s_multiple(std::cos(95.0 * 3.141592653589793 / 180.0), lo, hi), 0.1);
  EXPECT_EQ(d::skylut_x_mu_s_multiple(0.3, 0.3, 0.3), 0.0);
}

// The orders' grid's sun axis (generator): two uniform pieces, forward and inverse, with the
// knee at x = 8/15 and the ends at mu_lo and 1.
TEST(Mapping, OrdersSunAxisPair) {
  const double lo = std::cos(110.0 * 3.141592653589793 / 180.0), knee = d::skylut_orders_sun_knee();
  for (double x : unit_points(48)) {
    const double mu_s = d::skylut_mu_s_orders_from_x(x, lo);
    EXPECT_NEAR(d::skylut_x_mu_s_orders(mu_s, lo), x, 1e-15) << x;
    const float mf = f::skylut_mu_s_orders_from_x(float(x), float(lo));
    EXPECT_NEAR(f::skylut_x_mu_s_orders(mf, float(lo)), float(x), 4e-7f) << x;
  }
  EXPECT_EQ(d::skylut_mu_s_orders_from_x(0.0, lo), lo);
  EXPECT_NEAR(d::skylut_mu_s_orders_from_x(8.0 / 15.0, lo), knee, 1e-15);
  EXPECT_EQ(d::skylut_mu_s_orders_from_x(1.0, lo), 1.0);
  EXPECT_EQ(d::skylut_x_mu_s_orders(-1.0, lo), 0.0);  // below mu_lo: clamped
  // Denser below the knee: per unit of x, 15 / 8 (knee - lo) of mu_s (1.02) against 15 / 7
  // (1 - knee) above it (1.71).
  const double below = d::skylut_mu_s_orders_from_x(0.5, lo) - d::skylut_mu_s_orders_from_x(0.4, lo);
  const double above = d::skylut_mu_s_orders_from_x(0.9, lo) - d::skylut_mu_s_orders_from_x(0.8, lo);
  EXPECT_NEAR(below / above, (15.0 / 8.0) * (knee - lo) / ((15.0 / 7.0) * (1.0 - knee)), 1e-12);
  EXPECT_LT(below, above);
}

// The seam of the sun axis: the sun on the geometric horizon of any altitude is texel centre 0
// (u = 0.5 / n) of that altitude's slice, exactly, in double and in float (both compute
// m = (mu_h - mu_h) / (1 - mu_h) = 0 from the same skylut_horizon_mu). So a lookup at a
// shadow exit point, whose sun is on its own horizon, reads texel 0 of both altitude slices
// and never interpolates towards a sun texel with the point in the shadow.
TEST(Mapping, SunAxisSeamSitsOnEachAltitudesHorizon) {
  const int n = 40;
  for (double h : kAltitudes) {
    EXPECT_EQ(d::skylut_x_mu_s(kR, kH, h, d::skylut_horizon_mu(kR, h)), 0.0) << h;
    const float hf = float(h);
    EXPECT_EQ(f::skylut_x_mu_s(float(kR), float(kH), hf, f::skylut_horizon_mu(float(kR), hf)), 0.0f) << h;
    EXPECT_NEAR(d::skylut_tc_from_unit(0.0, n), 0.5 / n, 1e-15);
  }
  // Shadow exits computed in float as the sampler does (skylut_scattering_start, then the sun
  // cosine at the exit): within 3e-3 of x = 0 (measured worst 1.1e-3 over this grid: the
  // exit's float sun cosine is ~1e-7 off its horizon and x ~ (1 - x_lin)^0.6 amplifies
  // that), under 1/10 of the first texel (1/39).
  const float R = float(kR), H = float(kH);
  double worst = 0.0;
  for (float h : {1000.0f, 12000.0f, 40000.0f, 80000.0f})
    for (float mu : {-0.3f, -0.05f, 0.0f, 0.1f, 0.5f})
      for (float mu_s : {-0.3f, -0.2f, -0.12f, -0.05f})
        for (float c : {-0.9f, -0.3f, 0.3f, 0.9f}) {
          const float s = std::sqrt((1 - mu * mu) * (1 - mu_s * mu_s));
          const float nu = mu * mu_s + s * c;
          const bool ground = f::skylut_ray_hits_ground(R, h, mu);
          const float len = ground ? f::skylut_distance_to_ground(R, h, mu) : f::skylut_distance_to_top(R, H, h, mu);
          const float t0 = f::skylut_scattering_start(R, h, mu, mu_s, nu, len);
          if (!(t0 > 0.0f) || t0 >= len) continue;
          const float r_x = f::skylut_radius_along_ray(R, h, mu, t0);
          const float h_x = std::clamp(f::skylut_altitude_along_ray(R, h, mu, t0), 0.0f, H);
          const float mu_s_x = f::skylut_zenith_cosine_along_ray(R + h, mu_s, nu, t0, r_x);
          worst = std::max(worst, double(f::skylut_x_mu_s(R, H, h_x, mu_s_x)));
        }
  EXPECT_LE(worst, 3e-3);
}

// View-sun axis (mapping version 2): nu rescaled to the range mu and mu_s allow; x = 0 and 1
// are its ends (sun opposite / on the view's side in azimuth), round trip at slices (measured
// worst 2e-16; bound 1e-12), and x = 1 where nu cannot depend on the azimuth.
TEST(Mapping, ViewSunAxisPair) {
  for (double mu : {-0.99, -0.3, 0.0, 0.2, 0.8})
    for (double mu_s : {-0.4, -0.1, 0.0, 0.5, 0.95}) {
      const double s = std::sqrt((1 - mu * mu) * (1 - mu_s * mu_s));
      EXPECT_NEAR(d::skylut_nu_from_x(mu, mu_s, 0.0), mu * mu_s - s, 1e-15);
      EXPECT_NEAR(d::skylut_nu_from_x(mu, mu_s, 1.0), mu * mu_s + s, 1e-15);
      for (int k = 0; k < 13; ++k) {
        const double x = k / 12.0;
        EXPECT_NEAR(d::skylut_x_nu(mu, mu_s, d::skylut_nu_from_x(mu, mu_s, x)), x, 1e-12) << mu << " " << mu_s;
      }
      EXPECT_EQ(d::skylut_x_nu(mu, mu_s, -1.0), 0.0);  // outside the range: clamped
      EXPECT_EQ(d::skylut_x_nu(mu, mu_s, 1.0), 1.0);
    }
  EXPECT_EQ(d::skylut_x_nu(1.0, 0.3, 0.3), 1.0);  // view at the zenith
  EXPECT_EQ(d::skylut_x_nu(0.3, -1.0, -0.3), 1.0);  // sun at the nadir
  EXPECT_DOUBLE_EQ(d::skylut_nu_from_x(1.0, 0.5, 0.0), 0.5);
  // skylut_clamp_nu (shared math, no longer used by the mapping): nu within what mu, mu_s allow.
  EXPECT_NEAR(d::skylut_clamp_nu(-1.0, 1.0, 0.5), 0.5, 1e-15);
  EXPECT_NEAR(d::skylut_clamp_nu(1.0, 1.0, 0.5), 0.5, 1e-15);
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
      // The multiple component's sky half: x_lin within a few ulps as above (measured worst
      // 1.4e-7; bound 2e-6); its outer sqrt magnifies an error at the zenith (measured worst
      // 1.4e-4 in x; bound 1e-3 of the unit range, a fraction of one texel of 40).
      const double mu_m = d::skylut_mu_sky_multiple_from_x(kR, kH, h, x);
      const double got_m = f::skylut_x_mu_sky_multiple(float(kR), float(kH), float(h), float(mu_m));
      const double want_m = d::skylut_x_mu_sky_multiple(kR, kH, h, double(float(mu_m)));
      const double s_got = unwarp(got_m), s_want = unwarp(want_m);
      EXPECT_NEAR(s_got * s_got, s_want * s_want, 2e-6) << h << " " << x;
      EXPECT_NEAR(got_m, want_m, 1e-3) << h << " " << x;
      // Its ground half (measured worst 6.7e-5 in y from 1 mm to the top; bound 1e-3 as above).
      if (h > 0.0) {
        const double mu_g = d::skylut_mu_ground_multiple_from_x(kR, h, x);
        EXPECT_NEAR(f::skylut_x_mu_ground_multiple(float(kR), float(h), float(mu_g)),
                    d::skylut_x_mu_ground_multiple(kR, h, double(float(mu_g))), 1e-3) << h << " " << x;
      }
    }
  }
}

}  // namespace
