// The reference integral against closed forms. Each case must agree to <= 1e-6 relative at the
// default tolerance, and the reported error estimate must bound the true error (plus 1e-15,
// the rounding of the closed form itself in double).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/reference/reference.hpp"

namespace {
using skylut::atmosphere::Atmosphere;
using skylut::atmosphere::DensityType;
using skylut::reference::Geometry;
using skylut::reference::ReferenceIntegrator;
using skylut::atmosphere::Rgb;

constexpr double kRoundoff = 1e-15;

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

void expect_close_and_honest(const Rgb& got, const Rgb& want, double estimate, const char* what) {
  for (int c = 0; c < 3; ++c) {
    const double e = rel_err(got[c], want[c]);
    EXPECT_LE(e, 1e-6) << what << " channel " << c;
    EXPECT_LE(e, estimate + kRoundoff) << what << " channel " << c << ": dishonest estimate";
  }
}

// The closed forms below are of Rayleigh and Mie alone: the air of earth-single (no ozone layer).
Atmosphere earth() { return skylut::atmosphere::preset_atmosphere("earth-single"); }

// tau of an exponential column between altitudes h0 < h1 climbing vertically:
// integral of exp(-h/H) dh = H (exp(-h0/H) - exp(-h1/H)).
double vertical_column(double H, double h0, double h1) {
  return H * (std::exp(-h0 / H) - std::exp(-h1 / H));
}

TEST(ClosedForm, VerticalTransmittanceOfExponentialProfile) {
  const Atmosphere a = earth();
  const ReferenceIntegrator ref(a);
  const double top = a.thickness_m();
  for (double h0 : {0.0, 1000.0, 30e3}) {
    Rgb want;
    for (int c = 0; c < 3; ++c) {
      const double tau =
          a.rayleigh.extinction_per_m[c] *
              vertical_column(a.rayleigh.density.scale_height_m, h0, top) +
          a.mie.extinction_per_m[c] * vertical_column(a.mie.density.scale_height_m, h0, top);
      want[c] = std::exp(-tau);
    }
    const auto s = ref.evaluate(Geometry{h0, 0.0, 30.0, 0.0});
    EXPECT_FALSE(s.hits_ground);
    expect_close_and_honest(s.transmittance, want, s.error_estimate, "eval transmittance");
    expect_close_and_honest(ref.transmittance(h0, 1.0, top - h0), want, 1e-6, "segment");
  }
}

TEST(ClosedForm, HorizontalTransmittanceInConstantDensity) {
  Atmosphere a = earth();
  a.rayleigh.density.type = DensityType::constant;
  a.mie.density.type = DensityType::constant;
  const ReferenceIntegrator ref(a);
  const double R = a.bottom_radius_m, Rt = a.top_radius_m;
  const double length = std::sqrt((Rt - R) * (Rt + R));  // tangent from the ground to the top
  Rgb want;
  for (int c = 0; c < 3; ++c)
    want[c] = std::exp(-(a.rayleigh.extinction_per_m[c] + a.mie.extinction_per_m[c]) * length);
  const auto s = ref.evaluate(Geometry{0.0, 90.0, 45.0, 0.0});
  EXPECT_FALSE(s.hits_ground);
  expect_close_and_honest(s.transmittance, want, s.error_estimate, "horizontal");
}

// View and sun both at the zenith: T(camera, X) T(X, sun) = T(ground, top) for every X, so
// L_i = E P_i(1) beta_s,i D_i(ground, top) T(ground, top).
TEST(ClosedForm, ZenithSkyWithZenithSunFromTheGround) {
  for (const char* name : {"earth-single", "seed"}) {
    const Atmosphere a = skylut::atmosphere::preset_atmosphere(name);
    const ReferenceIntegrator ref(a);
    const double top = a.thickness_m();
    const double d_r = vertical_column(a.rayleigh.density.scale_height_m, 0.0, top);
    const double d_m = vertical_column(a.mie.density.scale_height_m, 0.0, top);
    const double p_r = 3.0 / (16.0 * std::numbers::pi) * 2.0;
    const double g = a.mie_phase.g;
    const double p_m = 3.0 / (8.0 * std::numbers::pi) * (1 - g * g) * 2.0 /
                       ((2 + g * g) * std::pow(1 - g, 3.0));  // (1 + g^2 - 2g)^1.5 = (1-g)^3
    Rgb want_r, want_m;
    for (int c = 0; c < 3; ++c) {
      const double t = std::exp(-(a.rayleigh.extinction_per_m[c] * d_r +
                                  a.mie.extinction_per_m[c] * d_m));
      want_r[c] = a.solar_irradiance[c] * p_r * a.rayleigh.scattering_per_m[c] * d_r * t;
      want_m[c] = a.solar_irradiance[c] * p_m * a.mie.scattering_per_m[c] * d_m * t;
    }
    const auto s = ref.evaluate(Geometry{0.0, 0.0, 0.0, 0.0});
    expect_close_and_honest(s.rayleigh, want_r, s.error_estimate, name);
    expect_close_and_honest(s.mie, want_m, s.error_estimate, name);
  }
}

// Looking straight down from the top, sun at the zenith, Rayleigh only (beta_e = beta_s = b):
// L = E P(-1) b integral_0^top exp(-h/H) exp(-2 b H (exp(-h/H) - y_t)) dh
//   = E P(-1) (1 - exp(-2 b H (1 - y_t))) / 2,   y_t = exp(-top/H)  (substitute y = exp(-h/H)).
TEST(ClosedForm, NadirFromTheTopWithZenithSunNoMie) {
  Atmosphere a = earth();
  a.mie = {};
  const ReferenceIntegrator ref(a);
  const double H = a.rayleigh.density.scale_height_m, top = a.thickness_m();
  const double y_t = std::exp(-top / H);
  const double p = 3.0 / (16.0 * std::numbers::pi) * 2.0;
  Rgb want;
  for (int c = 0; c < 3; ++c) {
    const double b = a.rayleigh.scattering_per_m[c];
    want[c] = p * -std::expm1(-2.0 * b * H * (1.0 - y_t)) / 2.0;
  }
  // From the top itself, and from space (the camera is moved to the entry point).
  for (double altitude : {top, 3.0 * top}) {
    const auto s = ref.evaluate(Geometry{altitude, 180.0, 0.0, 0.0});
    EXPECT_TRUE(s.hits_ground);
    expect_close_and_honest(s.radiance, want, s.error_estimate, "nadir");
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s.mie[c], 0.0);
  }
}

TEST(ClosedForm, ZeroDensityGivesFullTransmittanceAndNoLight) {
  Atmosphere a = earth();
  a.rayleigh.scattering_per_m = a.rayleigh.extinction_per_m = {0, 0, 0};
  a.mie.scattering_per_m = a.mie.extinction_per_m = {0, 0, 0};
  Atmosphere empty = earth();
  empty.rayleigh = {};
  empty.mie = {};
  for (const Atmosphere& atm : {a, empty}) {
    const ReferenceIntegrator ref(atm);
    for (const Geometry& g : {Geometry{0, 0, 0, 0}, Geometry{0, 90, 89, 10},
                              Geometry{5000, 120, 30, 180}, Geometry{2e5, 175, 60, 0}}) {
      const auto s = ref.evaluate(g);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(s.transmittance[c], 1.0);
        EXPECT_EQ(s.radiance[c], 0.0);
      }
      EXPECT_EQ(s.error_estimate, 0.0);
    }
  }
}

}  // namespace
