// The shared math (shared_math/skylut_math/*.glsl) as compiled for C++, in double and float.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "skylut/reference/quadrature.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
namespace d = skylut::shared_math::f64;
namespace f = skylut::shared_math::f32;

constexpr double kR = 6360e3, kH = 100e3;  // Earth preset radii (m)

TEST(RaySphere, DistanceToTopClosedForms) {
  EXPECT_DOUBLE_EQ(d::skylut_distance_to_top(kR, kH, 0.0, 1.0), kH);            // straight up
  EXPECT_DOUBLE_EQ(d::skylut_distance_to_top(kR, kH, 0.0, 0.0),
                   std::sqrt((kR + kH) * (kR + kH) - kR * kR));                   // horizontal
  EXPECT_DOUBLE_EQ(d::skylut_distance_to_top(kR, kH, 0.0, -1.0), kH + 2 * kR);    // through planet
  EXPECT_DOUBLE_EQ(d::skylut_distance_to_top(kR, kH, kH, 1.0), 0.0);              // at the top
}

TEST(RaySphere, GroundDistanceAndHorizonAreConsistent) {
  for (double h : {0.001, 1.0, 1000.0, 50e3}) {
    const double mu_h = d::skylut_horizon_mu(kR, h);
    EXPECT_TRUE(d::skylut_ray_hits_ground(kR, h, mu_h - 1e-9)) << h;
    EXPECT_FALSE(d::skylut_ray_hits_ground(kR, h, mu_h + 1e-9)) << h;
    // Straight down the distance is the altitude; the end point is on the ground.
    EXPECT_NEAR(d::skylut_distance_to_ground(kR, h, -1.0), h, 1e-12 * (kR + h));
    const double mu = mu_h - 1e-3;
    const double t = d::skylut_distance_to_ground(kR, h, mu);
    EXPECT_NEAR(d::skylut_altitude_along_ray(kR, h, mu, t), 0.0, 1e-6) << h;
  }
  EXPECT_FALSE(d::skylut_ray_hits_ground(kR, 0.0, 0.0));   // tangent ray is a sky ray
  EXPECT_TRUE(d::skylut_ray_hits_ground(kR, 0.0, -1e-12));
}

TEST(RaySphere, AltitudeAlongRayReachesTheTop) {
  for (double mu : {1.0, 0.3, 0.0, -0.01}) {
    const double t = d::skylut_distance_to_top(kR, kH, 1000.0, mu);
    EXPECT_NEAR(d::skylut_altitude_along_ray(kR, 1000.0, mu, t), kH, 1e-7 * kH) << mu;
  }
}

// Measured: with the textbook discriminant, float32 got the ground distance from 1 m
// altitude just below the horizon 23 % wrong and misclassified the ray. With the factored form,
// float against double at the same (float) mu: measured max 4.2e-7 relative over these cases
// (h 1 m to 1 km, 1e-2 to 1e-4 below the horizon); bound 1e-5.
TEST(RaySphere, Float32GroundDistanceNearHorizonIsRobust) {
  for (double h : {1.0, 10.0, 1000.0}) {
    for (double below : {1e-2, 1e-3, 1e-4}) {
      const double mu = d::skylut_horizon_mu(kR, h) - below;
      const float mu_f = static_cast<float>(mu);
      ASSERT_TRUE(f::skylut_ray_hits_ground(float(kR), float(h), mu_f)) << h << " " << below;
      const double ref = d::skylut_distance_to_ground(kR, h, double(mu_f));
      const double got = f::skylut_distance_to_ground(float(kR), float(h), mu_f);
      EXPECT_NEAR(got, ref, 1e-5 * ref) << "h=" << h << " below=" << below;
    }
  }
}

// A ray grazing the ground from high up, where the terms of the discriminant b^2 - h (2R + h)
// agree to ~1e-6 of their size: from 16.3347 km, 4e-6 deg below the horizon, the discriminant
// is ~4.3e5 m^2 against terms of 2.0e11 m^2. Plain float32 loses a few per cent of it (the
// ground point ~15 m off); the compensated form has a rounding-error bound of 2u |D| + 64u^2
// (b^2 + c) (tests/stress/test_stress_shared_math.cpp), ~1.2e-7 of D here, and the distance
// inherits half of D's relative error divided by (root + |b|) / root ~ 1e3: bounds 1e-6 for
// both, with margin over the derived bound.
TEST(RaySphere, Float32GroundDiscriminantAtGrazingRayIsCompensated) {
  // 7.4e-8 below the horizon cosine (about 4e-6 deg): D ~ 2 r^2 |mu_h| 7.4e-8 ~ 4.3e5 m^2.
  const float h = 16334.7f;
  const float mu = static_cast<float>(d::skylut_horizon_mu(kR, h) - 7.4e-8);
  const double D = d::skylut_ground_discriminant_compensated(kR, h, mu);
  const double D_float = f::skylut_ground_discriminant_compensated(float(kR), h, mu);
  ASSERT_GT(D, 0.0);
  ASSERT_LT(D, 1e-5 * h * (2 * kR + h));  // the cancellation this test is about
  EXPECT_NEAR(D_float, D, 1e-6 * D);
  const double t = d::skylut_distance_to_ground(kR, h, mu);
  EXPECT_NEAR(f::skylut_distance_to_ground(float(kR), h, mu), t, 1e-6 * t);
  // What the plain float formula (enough to decide ground or sky) gives here: the reason for
  // the compensation.
  EXPECT_GT(std::abs(double(f::skylut_ground_discriminant(float(kR), h, mu)) - D), 1e-2 * D);
}

TEST(RaySphere, Float32DistanceToTopMatchesDouble) {
  for (double h : {0.0, 1.0, 500.0, 20e3, 99e3}) {
    for (double mu : {-0.2, -0.01, 0.0, 0.01, 0.5, 1.0}) {
      const float mf = static_cast<float>(mu);
      const double ref = d::skylut_distance_to_top(kR, kH, h, double(mf));
      const double got = f::skylut_distance_to_top(float(kR), float(kH), float(h), mf);
      // float arithmetic on O(1e6 m) values: a few ulps relative (1 ulp = 6e-8).
      EXPECT_NEAR(got, ref, 1e-6 * ref + 1e-3) << h << " " << mu;
    }
  }
}

double sphere_integral(double (*phase)(double, double), double g) {
  auto f = [&](double nu) { return skylut::reference::quadrature::Vec<1>{2.0 * M_PI * phase(g, nu)}; };
  // The forward peak has width ~ (1 - g): split there so the adaptive rule finds it quickly.
  const double w = std::max(1.0 - std::abs(g), 1e-6);
  std::vector<std::pair<double, double>> iv{{-1.0, -1.0 + w}, {-1.0 + w, 1.0 - w}, {1.0 - w, 1.0}};
  skylut::reference::quadrature::Tolerance<1> tol;
  tol.relative = 1e-12;
  tol.max_intervals = 5000;
  return skylut::reference::quadrature::integrate<1>(f, iv, tol).value[0];
}

// skylut_scattering_start: 0 for a lit camera, the shadow's exit for a camera in the shadow
// (where the sun stands exactly on the geometric horizon), the ray length or more for a ray
// wholly in the shadow.
TEST(RaySphere, ScatteringStartIsTheShadowExit) {
  // Lit: sun at the zenith.
  EXPECT_EQ(d::skylut_scattering_start(kR, 1000.0, 0.3, 1.0, 0.3, 1e5), 0.0);
  // Night side, looking at the nadir: all shadow.
  EXPECT_GE(d::skylut_scattering_start(kR, 5000.0, -1.0, -0.5, 0.5, 5000.0), 5000.0);
  // Cameras in the shadow (30 km: sun 6.9 deg below the horizon plane, the geometric horizon
  // dips 5.6 deg; 60 km: 9.2 against 7.9 deg) looking up towards the sun's azimuth: they
  // leave the shadow part-way along the ray.
  for (const auto& [h, mu_s] : {std::pair{30000.0, -0.12}, std::pair{60000.0, -0.16}}) {
    const double mu = 0.2;
    const double nu = mu * mu_s + std::sqrt((1 - mu * mu) * (1 - mu_s * mu_s));
    const double len = d::skylut_distance_to_top(kR, kH, h, mu);
    const double t0 = d::skylut_scattering_start(kR, h, mu, mu_s, nu, len);
    ASSERT_GT(t0, 0.0) << h;
    ASSERT_LT(t0, len) << h;
    EXPECT_EQ(t0, d::skylut_shadow_bound(kR, h, mu, mu_s, nu, true));
    // At the exit the sun is on that point's geometric horizon. Double rounding of the
    // quadratic's root (t0 ~ 1e5 m, relative 1e-15) moves the cosine by ~1e-12; bound 1e-9.
    const double r = kR + h, r_x = d::skylut_radius_along_ray(kR, h, mu, t0);
    const double mu_s_x = d::skylut_zenith_cosine_along_ray(r, mu_s, nu, t0, r_x);
    const double h_x = d::skylut_altitude_along_ray(kR, h, mu, t0);
    EXPECT_NEAR(mu_s_x, d::skylut_horizon_mu(kR, h_x), 1e-9) << h;
  }
}

TEST(Phase, IntegratesToOneOverTheSphere) {
  auto rayleigh = [](double, double nu) { return d::skylut_rayleigh_phase(nu); };
  EXPECT_NEAR(sphere_integral(rayleigh, 0.0), 1.0, 1e-11);
  for (double g : {0.0, 0.5, 0.8, 0.888, 0.99, 0.999, -0.9}) {
    EXPECT_NEAR(sphere_integral(d::skylut_cornette_shanks_phase, g), 1.0, 1e-9) << g;
    EXPECT_NEAR(sphere_integral(d::skylut_henyey_greenstein_phase, g), 1.0, 1e-9) << g;
  }
}

// Measured: the textbook 1 + g^2 - 2 g nu is 7.4 % off at g = 0.999 in float.
// The factored base keeps float within 1e-5 of a long-double evaluation of the textbook form
// (measured: 2.4e-7; 1e-5 leaves margin for libm differences and is 4 decades below the failure).
TEST(Phase, StableForStrongForwardScattering) {
  for (double g : {0.9, 0.99, 0.999, 0.9999}) {
    for (double nu : {1.0, 0.99999, 0.999, 0.5, -1.0}) {
      const long double G = g, N = nu;
      const long double base = 1.0L + G * G - 2.0L * G * N;
      const long double ref = 3.0L / (8.0L * 3.141592653589793238462643L) * (1.0L - G * G) *
                              (1.0L + N * N) / ((2.0L + G * G) * powl(base, 1.5L));
      const double got_d = d::skylut_cornette_shanks_phase(g, nu);
      const double got_f = f::skylut_cornette_shanks_phase(float(g), float(nu));
      // Compare float against the reference at the float inputs.
      const long double Gf = float(g), Nf = float(nu);
      const long double base_f = (1.0L - Gf) * (1.0L - Gf) + 2.0L * Gf * (1.0L - Nf);
      const long double ref_f = 3.0L / (8.0L * 3.141592653589793238462643L) * (1.0L - Gf * Gf) *
                                (1.0L + Nf * Nf) / ((2.0L + Gf * Gf) * powl(base_f, 1.5L));
      EXPECT_NEAR(got_d / double(ref), 1.0, 1e-10) << g << " " << nu;
      EXPECT_NEAR(got_f / double(ref_f), 1.0, 1e-5) << g << " " << nu;
    }
  }
}

TEST(Density, ExponentialAndConstant) {
  EXPECT_DOUBLE_EQ(d::skylut_density(1.0 / 8000.0, 8000.0), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(d::skylut_density(0.0, 12345.0), 1.0);
}

}  // namespace

// Display transforms (display.glsl): the tone curve 1 - exp(-x) and the sRGB transfer function
// (IEC 61966-2-1) at values known in closed form; the Turbo fit at its ends (Mikhailov 2019:
// t = 0 is the constant terms (0.13572, 0.09140, 0.10667), dark blue; t = 1 is each fit's
// coefficients summed, (0.56586, 0.05039, -0.02552 clamped to 0), dark red) and clamped outside
// [0, 1]. Tolerances: double
// rounding of a few operations on O(1) values (1e-12).
TEST(SharedMath, DisplayTransformsAtKnownValues) {
  EXPECT_EQ(d::skylut_tone_curve(0.0), 0.0);
  EXPECT_EQ(d::skylut_tone_curve(-1.0), 0.0);
  EXPECT_NEAR(d::skylut_tone_curve(std::log(2.0)), 0.5, 1e-12);
  EXPECT_LT(d::skylut_tone_curve(50.0), 1.0 + 1e-15);
  EXPECT_EQ(d::skylut_srgb_encode(0.0), 0.0);
  EXPECT_NEAR(d::skylut_srgb_encode(1.0), 1.0, 1e-12);
  EXPECT_NEAR(d::skylut_srgb_encode(0.0031308), 12.92 * 0.0031308, 1e-12);  // the linear segment's end
  EXPECT_NEAR(d::skylut_srgb_encode(2.0), 1.0, 1e-12);                     // clamped
  EXPECT_NEAR(d::skylut_turbo_red(0.0), 0.13572138, 1e-12);
  EXPECT_NEAR(d::skylut_turbo_green(0.0), 0.09140261, 1e-12);
  EXPECT_NEAR(d::skylut_turbo_blue(0.0), 0.10667330, 1e-12);
  EXPECT_NEAR(d::skylut_turbo_red(1.0), 0.56585921, 1e-12);
  EXPECT_NEAR(d::skylut_turbo_green(1.0), 0.05038886, 1e-12);
  EXPECT_EQ(d::skylut_turbo_blue(1.0), 0.0);
  EXPECT_EQ(d::skylut_turbo_red(-3.0), d::skylut_turbo_red(0.0));
  EXPECT_EQ(d::skylut_turbo_blue(7.0), d::skylut_turbo_blue(1.0));
  // The map runs blue -> green -> red: green peaks inside, blue leads at 0.2, red at 0.8.
  EXPECT_GT(d::skylut_turbo_green(0.5), 0.9);
  EXPECT_GT(d::skylut_turbo_blue(0.2), d::skylut_turbo_red(0.2));
  EXPECT_GT(d::skylut_turbo_red(0.8), d::skylut_turbo_blue(0.8));
}
