// Properties of the reference that have no closed form: honest error estimates, convergence,
// the planet's shadow, symmetries, and the camera outside the shell.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "skylut/reference/geometry_set.hpp"
#include "skylut/reference/reference.hpp"

namespace {
using skylut::reference::Geometry;
using skylut::reference::ReferenceIntegrator;
using skylut::reference::ReferenceOptions;
using skylut::reference::SkySample;

double max_rel_diff(const SkySample& a, const SkySample& b) {
  double e = 0.0;
  for (int c = 0; c < 3; ++c) {
    for (auto [x, y] : {std::pair{a.radiance[c], b.radiance[c]},
                        std::pair{a.transmittance[c], b.transmittance[c]}}) {
      if (y != 0.0) e = std::max(e, std::abs(x - y) / std::abs(y));
      else if (x != 0.0) e = std::max(e, 1.0);
    }
  }
  return e;
}

ReferenceIntegrator make(double tolerance) {
  return ReferenceIntegrator(skylut::atmosphere::preset_atmosphere("earth"), ReferenceOptions{tolerance});
}

// Over a sample of the accuracy set, the estimate at 1e-6 bounds the difference to a 1e-11
// evaluation (whose own error is <= 1e-11, hence the 1e-11 slack), and the tolerance is met.
TEST(Reference, ErrorEstimateIsHonestOverTheAccuracySet) {
  const auto loose = make(1e-6), tight = make(1e-11);
  auto set = skylut::reference::accuracy_geometry_set(6360e3, 100e3, 300);
  for (const Geometry& g : set) {
    const auto a = loose.evaluate(g), b = tight.evaluate(g);
    EXPECT_LE(max_rel_diff(a, b), a.error_estimate + 1e-11)
        << g.altitude_m << " " << g.view_zenith_deg << " " << g.sun_zenith_deg << " "
        << g.azimuth_deg;
    EXPECT_LE(a.error_estimate, 1e-6);
    EXPECT_TRUE(a.converged);
  }
}

// The true error falls as the tolerance tightens, on the hard cases: grazing rays, the shadow
// boundary at twilight, and a ray that ends on the ground.
TEST(Reference, ConvergesAsToleranceTightens) {
  const auto exact = make(1e-12);
  for (const Geometry& g : {Geometry{0.0, 90.0, 60.0, 0.0}, Geometry{2000.0, 91.0, 96.0, 30.0},
                            Geometry{10.0, 95.0, 100.0, 170.0}, Geometry{50e3, 60.0, 110.0, 90.0},
                            Geometry{1.0, 89.99, 89.0, 0.0}}) {
    const auto want = exact.evaluate(g);
    double previous = 1.0;
    for (double tol : {1e-3, 1e-5, 1e-7, 1e-9}) {
      const auto got = make(tol).evaluate(g);
      const double err = max_rel_diff(got, want);
      EXPECT_LE(err, tol) << "tol " << tol << " at vz " << g.view_zenith_deg;
      EXPECT_LE(err, got.error_estimate + 1e-12);
      EXPECT_LE(err, std::max(previous, 1e-12)) << "error grew at tol " << tol;
      previous = std::max(err, 1e-13);
    }
  }
}

// An independent check of the shadow handling: a plain midpoint rule on a fine grid that asks
// at every node whether the sun ray hits the planet (no analytic cylinder, no splitting).
// Sunlight reaching a point just outside the shadow has crossed ~2 horizontal air columns: in
// blue that is a negligible jump (measured agreement < 2e-9 at N = 20000), in red a visible one,
// and the midpoint rule drops to O(1/N) across it: measured max 1.5e-5 at N = 20000 and 2.0e-6
// at N = 80000 (the difference falls with N, so it is the brute force's error). Tolerance 5e-5.
TEST(Reference, PlanetShadowMatchesBruteForce) {
  const auto atm = skylut::atmosphere::preset_atmosphere("earth");
  const ReferenceIntegrator ref(atm, ReferenceOptions{1e-8});
  const double R = atm.bottom_radius_m, H = atm.thickness_m();
  // Twilight rays that start in the shadow and leave it (sun 3-8 deg below the horizon).
  for (const Geometry& g : {Geometry{0.0, 80.0, 95.0, 0.0}, Geometry{0.0, 85.0, 98.0, 0.0},
                            Geometry{20e3, 85.0, 96.0, 0.0}, Geometry{5000.0, 70.0, 93.0, 90.0}}) {
    const double mu = std::cos(g.view_zenith_deg * M_PI / 180);
    const double nu = skylut::reference::view_sun_cosine(g);
    const double r0 = R + g.altitude_m, mus0 = std::cos(g.sun_zenith_deg * M_PI / 180);
    const double t_end = -r0 * mu + std::sqrt(r0 * r0 * mu * mu + (R + H) * (R + H) - r0 * r0);
    const int n = 20000;
    double sum[3] = {0, 0, 0};  // Rayleigh integral per channel
    int shadowed = 0;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * t_end / n;
      const double rt = std::sqrt(r0 * r0 + 2 * r0 * mu * t + t * t);
      const double ht = rt - R;
      const double mus = (r0 * mus0 + t * nu) / rt;
      const double horizon = -std::sqrt(std::max(0.0, 1 - (R / rt) * (R / rt)));
      if (mus < horizon) {  // the sun ray hits the ground: shadow
        ++shadowed;
        continue;
      }
      const auto tc = ref.column_density(g.altitude_m, mu, t);
      const double l_sun = -rt * mus + std::sqrt(rt * rt * mus * mus + (R + H) * (R + H) - rt * rt);
      const auto ts = ref.column_density(ht, mus, l_sun);
      for (int c = 0; c < 3; ++c) {
        const double tau = atm.rayleigh.extinction_per_m[c] * (tc.rayleigh_m + ts.rayleigh_m) +
                           atm.mie.extinction_per_m[c] * (tc.mie_m + ts.mie_m) +
                           atm.absorption.extinction_per_m[c] * (tc.absorption_m + ts.absorption_m);  // ozone
        sum[c] += std::exp(-ht / atm.rayleigh.density.scale_height_m) * std::exp(-tau);
      }
    }
    ASSERT_GT(shadowed, n / 100) << "the case must cross the shadow boundary";
    ASSERT_LT(shadowed, n - n / 100);
    const auto s = ref.evaluate(g);
    for (int c = 0; c < 3; ++c) {
      const double brute = sum[c] * t_end / n * atm.rayleigh.scattering_per_m[c] * 3.0 /
                           (16.0 * M_PI) * (1 + nu * nu) * atm.solar_irradiance[c];
      EXPECT_NEAR(s.rayleigh[c] / brute, 1.0, 5e-5)
          << g.view_zenith_deg << " " << g.sun_zenith_deg << " channel " << c;
    }
  }
}

TEST(Reference, FullyShadowedRayIsDark) {
  // Vertical ray from the ground with the sun 60 deg below the horizon: every point within 100 km
  // lies behind the planet ((R + h) sin 150 deg < R), so nothing is lit.
  const auto s = make(1e-6).evaluate(Geometry{0.0, 0.0, 150.0, 0.0});
  for (int c = 0; c < 3; ++c) EXPECT_EQ(s.radiance[c], 0.0);
  EXPECT_LT(s.transmittance[2], 1.0);
}

TEST(Reference, AzimuthSymmetry) {
  const auto ref = make(1e-9);
  for (double az : {10.0, 75.0, 160.0}) {
    const auto a = ref.evaluate(Geometry{1000.0, 80.0, 70.0, az});
    const auto b = ref.evaluate(Geometry{1000.0, 80.0, 70.0, -az});
    const auto c = ref.evaluate(Geometry{1000.0, 80.0, 70.0, 360.0 - az});
    EXPECT_LE(max_rel_diff(a, b), 1e-8);
    EXPECT_LE(max_rel_diff(a, c), 1e-8);
  }
}

TEST(Reference, CameraOutsideAndBelow) {
  const auto ref = make(1e-6);
  // From 1000 km up, looking up or past the limb: nothing.
  for (double vz : {0.0, 60.0, 100.0}) {
    const auto s = ref.evaluate(Geometry{1000e3, vz, 30.0, 0.0});
    EXPECT_TRUE(s.misses_atmosphere);
    EXPECT_EQ(s.radiance[0], 0.0);
    EXPECT_EQ(s.transmittance[0], 1.0);
  }
  // Looking down from space sees the lit planet's air column.
  const auto down = ref.evaluate(Geometry{1000e3, 180.0, 30.0, 0.0});
  EXPECT_FALSE(down.misses_atmosphere);
  EXPECT_TRUE(down.hits_ground);
  EXPECT_GT(down.radiance[2], 0.0);
  // The same ray seen from the top of the atmosphere is the same sky.
  const auto top = ref.evaluate(Geometry{100e3, 180.0, 30.0, 0.0});
  EXPECT_LE(max_rel_diff(down, top), 2e-6);
  // Under the ground: clamped to the ground, flagged.
  const auto below = ref.evaluate(Geometry{-50.0, 45.0, 30.0, 0.0});
  const auto ground = ref.evaluate(Geometry{0.0, 45.0, 30.0, 0.0});
  EXPECT_TRUE(below.altitude_clamped);
  EXPECT_EQ(max_rel_diff(below, ground), 0.0);
}

TEST(Reference, RejectsBadGeometryAndTolerance) {
  const auto ref = make(1e-6);
  EXPECT_THROW(ref.evaluate(Geometry{0.0, 181.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ref.evaluate(Geometry{0.0, 0.0, -1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ref.evaluate(Geometry{NAN, 0.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(make(0.5), std::invalid_argument);
  EXPECT_THROW(make(1e-13), std::invalid_argument);
}

TEST(Reference, BatchMatchesSingleEvaluation) {
  const auto ref = make(1e-6);
  auto set = skylut::reference::accuracy_geometry_set(6360e3, 100e3, 64);
  const auto batch = skylut::reference::evaluate_batch(ref, set, 2);
  for (std::size_t i = 0; i < set.size(); ++i)
    EXPECT_EQ(max_rel_diff(batch[i], ref.evaluate(set[i])), 0.0);
}

}  // namespace
