// The reference integral with an absorbing layer (atmosphere `absorption`): closed forms of the
// tent's column, the quadrature cut at its kinks, and the layer's effect on the sky.
#include <cmath>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut_math/shared_math.hpp"

namespace {

using skylut::atmosphere::Atmosphere;
using skylut::atmosphere::DensityType;

// earth-single with Bruneton 2017's ozone layer (tent 25 km +- 15 km).
Atmosphere with_ozone() {
  Atmosphere a = skylut::atmosphere::preset_atmosphere("earth-single");
  a.absorption.present = true;
  a.absorption.extinction_per_m = {0.650e-6, 1.881e-6, 0.085e-6};
  a.absorption.density = {DensityType::tent, 8000.0, 25000.0, 15000.0};
  return a;
}

// A vertical ray from the ground crosses the whole tent: its column is the tent's area, the
// half-width w (a triangle of height 1 and base 2 w), to the integrator's roundoff.
TEST(ReferenceAbsorption, VerticalTentColumnIsTheHalfWidth) {
  const skylut::reference::ReferenceIntegrator ref(with_ozone());
  const auto column = ref.column_density(0.0, 1.0, 100000.0);
  EXPECT_NEAR(column.absorption_m, 15000.0, 15000.0 * 1e-12);
  EXPECT_LE(column.abs_error_absorption_m, 1e-6 * 15000.0);
  // Transmittance to the top: exp(-(beta_R H_R (1 - e^-H/H_R) + beta_M ... + beta_A w)).
  const auto T = ref.transmittance(0.0, 1.0, 100000.0);
  for (int c = 0; c < 3; ++c) {
    const Atmosphere& a = ref.atmosphere();
    const double tau = a.rayleigh.extinction_per_m[c] * 8000.0 * -std::expm1(-100000.0 / 8000.0) +
                       a.mie.extinction_per_m[c] * 1200.0 * -std::expm1(-100000.0 / 1200.0) +
                       a.absorption.extinction_per_m[c] * 15000.0;
    EXPECT_NEAR(T[c], std::exp(-tau), std::exp(-tau) * 1e-9) << c;  // the default 1e-6 budget is far looser
  }
}

// A slant ray from 30 km dips to 22 km and rises to the top: it crosses the tent's peak (25 km)
// twice and its upper foot (40 km) once; its column against a brute-force midpoint sum of 2e6 steps (error below
// 1e-9 of the column: O(h^2) per kink).
TEST(ReferenceAbsorption, SlantColumnAcrossTheKinksMeetsItsErrorEstimate) {
  namespace sm = skylut::shared_math::f64;
  const Atmosphere a = with_ozone();
  const skylut::reference::ReferenceIntegrator ref(a);
  const double R = a.bottom_radius_m, h = 30000.0, mu = -0.05;
  const double length = sm::skylut_distance_to_top(R, a.thickness_m(), h, mu);
  const auto column = ref.column_density(h, mu, length, 1e-3);
  const int n = 2000000;
  double brute = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * length / n;
    brute += ref.absorption_density(sm::skylut_altitude_along_ray(R, h, mu, t));
  }
  brute *= length / n;
  EXPECT_GT(column.absorption_m, 1e5);  // the ray spends a long way in the layer
  EXPECT_NEAR(column.absorption_m, brute, std::max(column.abs_error_absorption_m, 1e-9 * brute) + 1e-9 * brute);
  EXPECT_LE(column.abs_error_absorption_m, 1e-3);
}

// Ozone absorbs in the Chappuis band: green most, blue least, so the zenith of a low sun loses
// more green than blue; with the layer present every radiance is lower, never higher.
TEST(ReferenceAbsorption, OzoneDimsTheLowSunSkyMostInGreen) {
  const skylut::reference::ReferenceIntegrator with(with_ozone());
  const skylut::reference::ReferenceIntegrator without(skylut::atmosphere::preset_atmosphere("earth-single"));
  const skylut::reference::Geometry zenith_at_sunset{0.0, 0.0, 89.0, 0.0};
  const auto a = with.evaluate(zenith_at_sunset), b = without.evaluate(zenith_at_sunset);
  double ratio[3];
  for (int c = 0; c < 3; ++c) {
    ratio[c] = a.radiance[c] / b.radiance[c];
    EXPECT_LT(ratio[c], 1.0) << c;
  }
  EXPECT_LT(ratio[1], ratio[0]);
  EXPECT_LT(ratio[0], ratio[2]);
  EXPECT_LE(a.error_estimate, 1e-6);
}

}  // namespace
