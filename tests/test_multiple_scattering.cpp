// The multiple-scattering reference (reference/multiple_scattering.hpp, docs/reference.md):
// its closed-form and limit checks. Every statistical bound is 4 standard errors of the
// estimate (a normal mean lies outside it with probability 6e-5; the seeds are fixed, so a
// run is reproducible and a pass is not luck that changes from run to run).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/reference/multiple_scattering.hpp"
#include "skylut/reference/reference.hpp"

namespace {

using skylut::atmosphere::Atmosphere;
using skylut::reference::Geometry;
using skylut::reference::MultipleScatteringOptions;
using skylut::reference::MultipleScatteringTracer;

constexpr double kSigmas = 4.0;

Atmosphere earth_single() { return skylut::atmosphere::preset_atmosphere("earth-single"); }

// Every coefficient times `scale` (the optically thin limit as scale -> 0).
Atmosphere scaled(Atmosphere a, double scale) {
  for (auto* c : {&a.rayleigh, &a.mie})
    for (int i = 0; i < 3; ++i) {
      c->scattering_per_m[i] *= scale;
      c->extinction_per_m[i] *= scale;
    }
  for (int i = 0; i < 3; ++i) a.absorption.extinction_per_m[i] *= scale;
  return a;
}

MultipleScatteringOptions paths(long n, std::uint64_t seed = 7) {
  MultipleScatteringOptions o;
  o.paths = n;
  o.seed = seed;
  return o;
}

// Order 1 of the path tracer is single scattering: it must agree with the deterministic
// reference within the tracer's standard error (the reference's own error, 1e-6, is far below).
TEST(MultipleScattering, OrderOneIsTheSingleScatteringReference) {
  Atmosphere a = earth_single();
  a.ground_albedo = {0.3, 0.3, 0.3};  // the ground must not leak into order 1
  const skylut::reference::ReferenceIntegrator reference(a);
  const MultipleScatteringTracer tracer(a, paths(16384));
  for (const Geometry& g : {Geometry{0, 60, 30, 90}, Geometry{1000, 89, 80, 0}, Geometry{20000, 100, 45, 180},
                            Geometry{0, 45, 95, 0}}) {
    SCOPED_TRACE(std::to_string(g.altitude_m) + " m, view " + std::to_string(g.view_zenith_deg) + ", sun " +
                 std::to_string(g.sun_zenith_deg));
    const auto ref = reference.evaluate(g);
    const auto mc = tracer.evaluate(g);
    for (int c = 0; c < 3; ++c) {
      const double se = mc.orders[0].standard_error[c];
      EXPECT_NEAR(mc.orders[0].radiance[c], ref.radiance[c], kSigmas * se + ref.error_estimate * ref.radiance[c])
          << "channel " << c << ", standard error " << se;
      if (g.sun_zenith_deg < 90.0) {
        EXPECT_LT(se, 0.05 * ref.radiance[c]);  // a test that can resolve 5 % (sun up)
      }
    }
  }
}

// Energy conservation: with nothing absorbed (no absorbing layer, Mie extinction = scattering,
// ground albedo 1) every photon that enters through the top leaves through it.
TEST(MultipleScattering, NothingAbsorbedMeansAllFluxLeavesTheTop) {
  Atmosphere a = earth_single();
  a.mie.extinction_per_m = a.mie.scattering_per_m;
  a.ground_albedo = {1, 1, 1};
  MultipleScatteringOptions o = paths(1 << 19);
  o.max_order = 1000;
  const MultipleScatteringTracer tracer(a, o);
  for (const double sun : {0.0, 89.0}) {  // the sun overhead and grazing the top
    for (int c : {2}) {  // blue: the most scattering, the longest paths
      SCOPED_TRACE("sun " + std::to_string(sun) + ", channel " + std::to_string(c));
      const auto balance = tracer.energy_balance(sun, c);
      EXPECT_EQ(balance.absorbed_air_fraction, 0.0);
      EXPECT_EQ(balance.absorbed_ground_fraction, 0.0);
      const double out = balance.escaped_fraction + balance.unfinished_fraction;
      EXPECT_NEAR(out, 1.0, 1e-3);  // the 0.1 % of the specification
      EXPECT_NEAR(out, 1.0, kSigmas * balance.escaped_standard_error + 1e-12);
      EXPECT_LT(balance.unfinished_fraction, 1e-4);
      EXPECT_LT(balance.escaped_standard_error, 2.5e-4);  // 4 of them fit in the 0.1 %
    }
  }
}

// With absorption and a dark ground the fractions still add up, and each is where physics puts
// it: the ground absorbs (1 - albedo) of what reaches it, so with albedo 0.5 it takes a share.
TEST(MultipleScattering, AbsorbedAndEscapedFluxAddUpToTheEnteringFlux) {
  Atmosphere a = earth_single();
  a.ground_albedo = {0.5, 0.5, 0.5};
  // Henyey-Greenstein is sampled exactly (weight 1), so the weights booked add up exactly;
  // Cornette-Shanks's weights add up only on average.
  a.mie_phase.type = skylut::atmosphere::PhaseType::henyey_greenstein;
  const MultipleScatteringTracer tracer(a, paths(1 << 16));
  const auto b = tracer.energy_balance(30.0, 1);
  EXPECT_NEAR(b.escaped_fraction + b.absorbed_air_fraction + b.absorbed_ground_fraction + b.unfinished_fraction,
              1.0, 1e-9);  // bookkeeping of the same weights: rounding only
  EXPECT_GT(b.absorbed_ground_fraction, 0.2);
  EXPECT_GT(b.absorbed_air_fraction, 0.0);  // Mie extinction exceeds its scattering
}

// Optically thin limit: with a black ground, order 2 needs two scattering events, so halving
// every coefficient divides it by 4, order 1 by 2, up to the attenuation along the light's
// path: a relative correction of at most the optical depth at scale 1e-3 of the longest path,
// the horizontal chord from the ground (35 x the vertical 2.6e-4 of blue): 1 %.
TEST(MultipleScattering, OrderTwoScalesAsTheSquareOfTheCoefficientsInThinAir) {
  const Geometry g{0, 70, 40, 60};
  const auto thin = MultipleScatteringTracer(scaled(earth_single(), 2e-3), paths(1 << 18, 3)).evaluate(g);
  const auto thinner = MultipleScatteringTracer(scaled(earth_single(), 1e-3), paths(1 << 18, 5)).evaluate(g);
  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE("channel " + std::to_string(c));
    const double r2 = thin.orders[1].radiance[c] / thinner.orders[1].radiance[c];
    // Standard error of the ratio from those of the two means (first-order propagation).
    const double se2 = r2 * std::hypot(thin.orders[1].standard_error[c] / thin.orders[1].radiance[c],
                                       thinner.orders[1].standard_error[c] / thinner.orders[1].radiance[c]);
    EXPECT_NEAR(r2, 4.0, kSigmas * se2 + 4.0 * 0.01);
    EXPECT_LT(se2, 0.1);  // resolves 2.5 % of the ratio
    const double r1 = thin.orders[0].radiance[c] / thinner.orders[0].radiance[c];
    EXPECT_NEAR(r1, 2.0, 0.01);
  }
}

// The same seed gives the same numbers whatever the thread count; another seed other numbers
// within the error.
TEST(MultipleScattering, SeededResultsDoNotDependOnThreads) {
  const Atmosphere a = earth_single();
  const Geometry g{500, 80, 60, 30};
  MultipleScatteringOptions one = paths(8192, 11), four = paths(8192, 11);
  one.threads = 1;
  four.threads = 4;
  const auto x = MultipleScatteringTracer(a, one).evaluate(g);
  const auto y = MultipleScatteringTracer(a, four).evaluate(g);
  EXPECT_EQ(x.multiple.radiance, y.multiple.radiance);
  EXPECT_EQ(x.multiple.standard_error, y.multiple.standard_error);
  const auto z = MultipleScatteringTracer(a, paths(8192, 12)).evaluate(g);
  EXPECT_NE(x.multiple.radiance, z.multiple.radiance);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(x.multiple.radiance[c], z.multiple.radiance[c],
                kSigmas * std::hypot(x.multiple.standard_error[c], z.multiple.standard_error[c]));
}

// --target-error doubles the paths until the standard error is below the target.
TEST(MultipleScattering, TargetErrorIsReached) {
  MultipleScatteringOptions o = paths(4096, 2);
  o.target_relative_error = 0.01;
  const auto m = MultipleScatteringTracer(earth_single(), o).evaluate({0, 60, 30, 0});
  EXPECT_GT(m.paths, 4096);
  for (int c = 0; c < 3; ++c) EXPECT_LE(m.multiple.standard_error[c], 0.01 * m.multiple.radiance[c]);
  EXPECT_LE(m.multiple_error_estimate, 0.03);  // 3 standard errors
  EXPECT_LT(m.truncated_fraction, 1e-6);       // order 64 adds nothing measurable
}

TEST(MultipleScattering, BadOptionsAreRefusedByName) {
  MultipleScatteringOptions o;
  o.paths = 0;
  EXPECT_THROW(MultipleScatteringTracer(earth_single(), o), std::invalid_argument);
  o = {};
  o.max_order = 1;
  try {
    MultipleScatteringTracer(earth_single(), o);
    ADD_FAILURE() << "max_order 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_order = 1 is out of range"), std::string::npos) << e.what();
  }
}

}  // namespace
