// Multiple scattering in the OpenCL bake: the fast approximation of Hillaire 2020
// (`--multiple-scattering approx`) and the iterated orders of Bruneton 2017 (`orders`), measured
// against the Monte Carlo reference
// (reference/multiple_scattering.hpp): the whole sky, single + multiple, on the earth preset.
// Labels "opencl": the tests skip without an OpenCL device.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/bench/multiple_scattering_bench.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/reference/multiple_scattering.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/reference/sky_irradiance.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;

double quantile(std::vector<double> e, double q) {
  std::sort(e.begin(), e.end());
  return e.empty() ? 0.0 : e[std::min(e.size() - 1, static_cast<std::size_t>(q * double(e.size())))];
}


struct MsCase {
  atmosphere::Atmosphere atmosphere = atmosphere::preset_atmosphere("earth");
  std::string skip;
  generator::BakedTables approx;
  // Sun-up views from the ground, a mountain and the stratosphere: zenith, mid-sky, near the
  // horizon and down to the ground, towards and away from the sun (skylut bench's set).
  std::vector<reference::Geometry> set = bench::multiple_scattering_sun_up_set();
  std::vector<reference::SkySample> single;
  std::vector<reference::MultipleScatteringSample> multiple;
};

MsCase& ms_case() {
  static MsCase s = [] {
    MsCase x;
    generator::BakeOptions o;
    o.multiple_scattering = generator::MultipleScattering::approx;
    try {
      x.approx = generator::OpenClGenerator().bake(x.atmosphere, o);
    } catch (const generator::GeneratorError& e) {
      x.skip = std::string("no OpenCL device: ") + e.what();
      return x;
    }
    const reference::ReferenceIntegrator ref(x.atmosphere);
    reference::MultipleScatteringOptions mo;
    mo.paths = 1 << 16;  // its 3-sigma error: median ~1 % of the total, below the approximation's
    const reference::MultipleScatteringTracer tracer(x.atmosphere, mo);
    for (const auto& g : x.set) {
      x.single.push_back(ref.evaluate(g));
      x.multiple.push_back(tracer.evaluate(g));
    }
    return x;
  }();
  return s;
}

// The approx table is the single-scattering table, bit for bit, plus its multiple component
// (docs/lut_format.md "Multiple scattering"): positive in almost every texel, the shadowed rays
// included, whose single scattering is exactly 0 (the source lights the planet's shadow).
TEST(MultipleScatteringBake, ApproxAddsAMultipleComponentBesideTheSingleScattering) {
  MsCase& s = ms_case();
  if (!s.skip.empty()) GTEST_SKIP() << s.skip;
  const generator::BakedTables none = generator::OpenClGenerator().bake(s.atmosphere, generator::BakeOptions{});
  const auto& a = s.approx.scattering->pixels;
  const auto& b = none.scattering->pixels;
  ASSERT_EQ(s.approx.scattering->channels(), 9);  // Rayleigh, Mie, multiple RGB per texel (log-encoded)
  ASSERT_EQ(none.scattering->channels(), 6);
  ASSERT_EQ(a.size() / 9, b.size() / 6);
  EXPECT_EQ(s.approx.scattering->meta.multiple_scattering, "approx");
  EXPECT_TRUE(s.approx.scattering->meta.multiple);
  EXPECT_EQ(none.scattering->meta.multiple_scattering, "none");
  const float zero = static_cast<float>(std::log(lut_formats::kScatteringZero));
  std::size_t positive = 0, dark = 0, dark_lit_by_multiple = 0;
  const std::size_t texels = b.size() / 6;
  for (std::size_t i = 0; i < texels; ++i) {
    for (int c = 0; c < 6; ++c) ASSERT_EQ(a[i * 9 + c], b[i * 6 + c]) << "texel " << i << " channel " << c;
    const bool multiple = a[i * 9 + 6] > zero && a[i * 9 + 7] > zero && a[i * 9 + 8] > zero;
    positive += multiple;
    if (b[i * 6 + 1] < zero) {  // a ray wholly in the planet's shadow: no single scattering
      ++dark;
      dark_lit_by_multiple += multiple;
    }
  }
  std::printf("approx: multiple component > 0 in %zu of %zu texels; %zu of %zu wholly shadowed rays lit by it\n",
              positive, texels, dark_lit_by_multiple, dark);
  EXPECT_GT(positive, texels * 99 / 100);  // measured: every texel (the source is > 0 wherever light reaches)
  EXPECT_GT(dark, 0u);
  EXPECT_EQ(dark_lit_by_multiple, dark);
  EXPECT_GT(s.approx.timing.multiple_scattering_kernel_s, 0.0);
  std::printf("kernel time (one run): single scattering %.3f s; approx: its table and the multiple component %.3f s "
              "+ scattering %.3f s "
              "(ratio %.2f)\n",
              none.timing.transmittance_kernel_s + none.timing.scattering_kernel_s,
              s.approx.timing.multiple_scattering_kernel_s,
              s.approx.timing.transmittance_kernel_s + s.approx.timing.scattering_kernel_s,
              (s.approx.timing.transmittance_kernel_s + s.approx.timing.multiple_scattering_kernel_s +
               s.approx.timing.scattering_kernel_s) /
                  (none.timing.transmittance_kernel_s + none.timing.scattering_kernel_s));
}

// The approx tables are far closer to the full sky (single + Monte Carlo multiple) than single
// scattering is, on every statistic; the bounds are the measured values rounded up (printed),
// so a regression of the approximation fails.
TEST(MultipleScatteringBake, ApproxTablesAgainstTheMonteCarloReference) {
  MsCase& s = ms_case();
  if (!s.skip.empty()) GTEST_SKIP() << s.skip;
  const runtime_cpp::CpuSampler sampler(s.atmosphere, s.approx.transmittance, s.approx.scattering);
  std::vector<double> e_approx, e_single, mc_error;
  for (std::size_t i = 0; i < s.set.size(); ++i) {
    const auto& g = s.set[i];
    const auto lut = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    double worst_a = 0.0, worst_s = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double total = s.single[i].rayleigh[c] + s.single[i].mie[c] + s.multiple[i].multiple.radiance[c];
      worst_a = std::max(worst_a, std::abs(lut.radiance[c] / total - 1.0));
      worst_s = std::max(worst_s, std::abs(s.single[i].radiance[c] / total - 1.0));
    }
    e_approx.push_back(worst_a);
    e_single.push_back(worst_s);
    // The reference's own error relative to the total: 3 standard errors of `multiple`.
    double m = 0.0, t = 0.0;
    for (int c = 0; c < 3; ++c) {
      m = std::max(m, 3.0 * s.multiple[i].multiple.standard_error[c]);
      t = std::max(t, s.single[i].radiance[c] + s.multiple[i].multiple.radiance[c]);
    }
    mc_error.push_back(m / t);
  }
  std::printf("earth, %zu sun-up geometries, against single + Monte Carlo multiple (2^16 paths, its 3-sigma error "
              "median %.3g %%, max %.3g %% of the total):\n"
              "  approx tables: median %.3g %%, p90 %.3g %%, max %.3g %%\n"
              "  single scattering alone: median %.3g %%, p90 %.3g %%, max %.3g %%\n",
              s.set.size(), 100 * quantile(mc_error, 0.5), 100 * quantile(mc_error, 1.0),
              100 * quantile(e_approx, 0.5), 100 * quantile(e_approx, 0.9), 100 * quantile(e_approx, 1.0),
              100 * quantile(e_single, 0.5), 100 * quantile(e_single, 0.9), 100 * quantile(e_single, 1.0));
  EXPECT_LT(quantile(e_approx, 0.5), 0.25 * quantile(e_single, 0.5));
  EXPECT_LT(quantile(e_approx, 1.0), 0.5 * quantile(e_single, 1.0));
  // Measured (2^16 paths, one run): median 2.24 %, p90 5.4 %, max 16.2 % (3 km, 30 deg below the
  // horizontal, sun 88 deg: the approximation's underestimate on long rays); bounds rounded up.
  EXPECT_LE(quantile(e_approx, 0.5), 0.025);
  EXPECT_LE(quantile(e_approx, 0.9), 0.06);
  EXPECT_LE(quantile(e_approx, 1.0), 0.17);
  EXPECT_LT(quantile(mc_error, 0.5), quantile(e_approx, 0.5));  // the reference resolves it
}

// Errors of the LUT's total radiance against single + Monte Carlo multiple, max over channels.
std::vector<double> total_errors(const MsCase& s, const generator::BakedTables& tables) {
  const runtime_cpp::CpuSampler sampler(s.atmosphere, tables.transmittance, tables.scattering);
  std::vector<double> out;
  for (std::size_t i = 0; i < s.set.size(); ++i) {
    const auto& g = s.set[i];
    const auto lut = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double total = s.single[i].rayleigh[c] + s.single[i].mie[c] + s.multiple[i].multiple.radiance[c];
      worst = std::max(worst, std::abs(lut.radiance[c] / total - 1.0));
    }
    out.push_back(worst);
  }
  return out;
}

// The orders' geometric tail (the orders above the last computed as a series with the ratio of
// the last two): the default stop (0.1 %) against a bake run to 10^-6, whose own tail is 10^3
// times smaller. The multiple component per texel (log-encoded, so a difference is a relative
// error) agrees within the 0.1 % that the stop promises (measured: max 0.076 %, mean 0.0005 %),
// with fewer orders than the plain criterion (an order adding < 0.1 %) would take.
TEST(MultipleScatteringBake, OrdersTailMatchesTheConvergedSum) {
  const atmosphere::Atmosphere earth = atmosphere::preset_atmosphere("earth");
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::orders;
  generator::BakedTables fast, tight;
  try {
    fast = generator::OpenClGenerator().bake(earth, o);
  } catch (const generator::GeneratorError& e) {
    GTEST_SKIP() << "no OpenCL device: " << e.what();
  }
  o.multiple_scattering_tolerance = 1e-6;
  o.multiple_scattering_max_orders = 32;
  tight = generator::OpenClGenerator().bake(earth, o);
  const auto& tf = fast.timing;
  ASSERT_EQ(tf.multiple_scattering_tail_change.size(), std::size_t(tf.multiple_scattering_orders - 2));
  EXPECT_LT(tf.multiple_scattering_tail_change.back(), 1e-3);
  EXPECT_GE(tf.multiple_scattering_order_share.back(), 1e-3) << "the plain criterion would have stopped as early";
  EXPECT_GT(tight.timing.multiple_scattering_orders, tf.multiple_scattering_orders);
  const std::vector<float>& a = fast.scattering->pixels;
  const std::vector<float>& b = tight.scattering->pixels;
  ASSERT_EQ(a.size(), b.size());
  const int channels = fast.scattering->channels();
  ASSERT_EQ(channels, 9);  // Rayleigh, Mie, multiple RGB per texel
  double worst = 0.0, sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); i += std::size_t(channels)) {
    for (int c = 0; c < 6; ++c) ASSERT_EQ(a[i + std::size_t(c)], b[i + std::size_t(c)]) << "single scattering moved";
    for (int c = 6; c < 9; ++c) {
      const double d = std::abs(double(a[i + std::size_t(c)]) - double(b[i + std::size_t(c)]));
      worst = std::max(worst, d);
      sum += d;
      ++n;
    }
  }
  std::printf("orders: %d (tail change %.3g, share %.3g) against %d to 1e-6: multiple component max %.3g %%, mean "
              "%.3g %%\n", tf.multiple_scattering_orders, tf.multiple_scattering_tail_change.back(),
              tf.multiple_scattering_order_share.back(), tight.timing.multiple_scattering_orders, 100 * worst,
              100 * sum / double(n));
  EXPECT_LT(worst, 1e-3);
}

// Iterated orders (Bruneton 2017) against the same reference: converged (each order adds less
// than the one before, the estimate with the tail changed by < 0.1 % at the last), and closer
// to the full sky than the approximation at the median, p90 and max. Bounds: the measured values
// (printed) rounded up.
TEST(MultipleScatteringBake, OrdersConvergeAndBeatTheApproximation) {
  MsCase& s = ms_case();
  if (!s.skip.empty()) GTEST_SKIP() << s.skip;
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::orders;
  const generator::BakedTables orders = generator::OpenClGenerator().bake(s.atmosphere, o);
  EXPECT_EQ(orders.scattering->meta.multiple_scattering, "orders");
  const auto& t = orders.timing;
  ASSERT_EQ(t.multiple_scattering_order_share.size(), std::size_t(t.multiple_scattering_orders - 1));
  EXPECT_GE(t.multiple_scattering_orders, 4);
  EXPECT_LT(t.multiple_scattering_orders, o.multiple_scattering_max_orders) << "did not converge";
  EXPECT_LT(t.multiple_scattering_tail_change.back(), 1e-3);
  for (std::size_t k = 2; k < t.multiple_scattering_order_share.size(); ++k)
    EXPECT_LT(t.multiple_scattering_order_share[k], t.multiple_scattering_order_share[k - 1]) << "order " << k + 2;
  const std::vector<double> e_orders = total_errors(s, orders), e_approx = total_errors(s, s.approx);
  std::printf("orders: %d orders (shares", t.multiple_scattering_orders);
  for (double v : t.multiple_scattering_order_share) std::printf(" %.3g", v);
  std::printf("), %.1f s of kernels\n  against single + Monte Carlo multiple on %zu sun-up geometries: orders "
              "median %.3g %%, p90 %.3g %%, max %.3g %%; approx median %.3g %%, p90 %.3g %%, max %.3g %%\n",
              t.multiple_scattering_kernel_s, s.set.size(), 100 * quantile(e_orders, 0.5),
              100 * quantile(e_orders, 0.9), 100 * quantile(e_orders, 1.0), 100 * quantile(e_approx, 0.5),
              100 * quantile(e_approx, 0.9), 100 * quantile(e_approx, 1.0));
  std::vector<std::size_t> worst(s.set.size());
  for (std::size_t i = 0; i < worst.size(); ++i) worst[i] = i;
  std::sort(worst.begin(), worst.end(), [&](std::size_t a, std::size_t b) { return e_orders[a] > e_orders[b]; });
  for (std::size_t k = 0; k < 5; ++k) {
    const auto& g = s.set[worst[k]];
    std::printf("  worst %zu: %.0f m, view %.0f, sun %.0f, azimuth %.0f: orders %.3g %%, approx %.3g %%\n", k + 1,
                g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg, 100 * e_orders[worst[k]],
                100 * e_approx[worst[k]]);
  }
  for (double q : {0.5, 0.9, 1.0}) EXPECT_LT(quantile(e_orders, q), quantile(e_approx, q)) << "quantile " << q;
  // Measured (2^16 paths, one run): median 0.403 %, p90 0.821 %, max 1.86 % (approx 2.24 %, 5.4 %,
  // 16.2 %); the reference's own 3-sigma error has a median of 1.04 % and a max of 2.16 %, so the
  // median and p90 are mostly the reference's. The max, 3 km up, 30 deg below the horizontal,
  // sun 88 deg, reads 0.55 % against 2e6 paths (on the mapping before version 4, whose view axis
  // put every view within 68 deg of the nadir in one interval there, 2.1 %; docs/accuracy.md
  // "Iterated orders"). Bounds rounded up.
  EXPECT_LE(quantile(e_orders, 0.5), 0.005);
  EXPECT_LE(quantile(e_orders, 0.9), 0.011);
  EXPECT_LE(quantile(e_orders, 1.0), 0.025);
}

// Order 2 alone (--max-orders 2: no tail), a black ground (the sky's part, where the orders'
// grid interpolates), the zenith at noon from the ground, against 4e6 Monte Carlo paths. The
// view is a node of the table, so the error is the orders' grid's: its radiance grids hold
// L H / d (with L itself, and J, blue read 1.1 % low here), the density J / sigma_s, and the
// Mie part of the sphere's sum is divided by the rule's integral of the phase (without it red
// read 0.8 % low). Measured against 6e6 paths (standard error 0.08-0.12 %): -0.39 %, -0.19 %,
// -0.09 % in R, G, B. Bound: 0.5 % plus three standard errors of this run's reference.
TEST(MultipleScatteringBake, OrderTwoAtTheZenithMatchesTheReference) {
  atmosphere::Atmosphere air = atmosphere::preset_atmosphere("earth");
  air.ground_albedo = {0.0, 0.0, 0.0};
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::orders;
  o.multiple_scattering_max_orders = 2;
  o.scattering_size_r = 8;  // the zenith at noon from the ground is a texel's centre at any size
  o.scattering_size_mu = 16;
  o.scattering_size_mu_s = 8;
  o.scattering_size_nu = 4;
  generator::BakedTables tables;
  try {
    tables = generator::OpenClGenerator().bake(air, o);
  } catch (const generator::GeneratorError& e) {
    GTEST_SKIP() << "no OpenCL device: " << e.what();
  }
  const runtime_cpp::CpuSampler sampler(air, tables.transmittance, tables.scattering);
  const auto lut = sampler.sample(0.0, 0.0, 0.0, 0.0);
  reference::MultipleScatteringOptions mo;
  mo.paths = 4000000;
  mo.max_order = 2;
  const reference::MultipleScatteringSample ref =
      reference::MultipleScatteringTracer(air, mo).evaluate(reference::Geometry{0.0, 0.0, 0.0, 0.0});
  ASSERT_GE(ref.orders.size(), 2u);
  for (int c = 0; c < 3; ++c) {
    const double want = ref.orders[1].radiance[c], se = ref.orders[1].standard_error[c];
    std::printf("order 2 at the zenith, channel %d: tables %.6g, reference %.6g +- %.2g (%+.3f %%)\n", c,
                lut.multiple[c], want, se, 100 * (lut.multiple[c] / want - 1));
    EXPECT_NEAR(lut.multiple[c], want, 0.005 * want + 3 * se) << "channel " << c;
  }
}

// Stopped before converging (2 orders, where the earth preset needs 10), the bake says so in
// its warnings (the manifest's, and the CLI's on stderr), naming the share the last order added.
TEST(MultipleScatteringBake, OrdersThatDoNotConvergeWarn) {
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::orders;
  o.multiple_scattering_max_orders = 2;
  o.scattering_size_r = 8;  // the table's size does not matter here
  o.scattering_size_mu = 16;
  o.scattering_size_mu_s = 8;
  o.scattering_size_nu = 4;
  generator::BakedTables t;
  try {
    t = generator::OpenClGenerator().bake(atmosphere::preset_atmosphere("earth"), o);
  } catch (const generator::GeneratorError& e) {
    GTEST_SKIP() << "no OpenCL device: " << e.what();
  }
  EXPECT_EQ(t.timing.multiple_scattering_orders, 2);
  ASSERT_EQ(t.timing.warnings.size(), 1u);
  EXPECT_NE(t.timing.warnings[0].find("multiple scattering by orders did not converge: order 2, the last computed, "
                                      "still added 100 %"),
            std::string::npos)
      << t.timing.warnings[0];
}

TEST(MultipleScatteringBake, TheMethodsParseAndOrdersAreBounded) {
  EXPECT_EQ(generator::parse_multiple_scattering("approx"), generator::MultipleScattering::approx);
  EXPECT_EQ(generator::parse_multiple_scattering("orders"), generator::MultipleScattering::orders);
  EXPECT_EQ(generator::parse_multiple_scattering("Approx"), std::nullopt);
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::orders;
  EXPECT_NO_THROW(generator::validate_bake_options(o));
  o.multiple_scattering_max_orders = 1;
  try {
    generator::validate_bake_options(o);
    ADD_FAILURE() << "one order accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 <= orders <= 64"), std::string::npos) << e.what();
  }
  o.multiple_scattering_max_orders = 16;
  o.rayleigh = false;
  try {
    generator::validate_bake_options(o);
    ADD_FAILURE() << "orders without the Rayleigh component accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--multiple-scattering orders: the scattering table must hold the Rayleigh"),
              std::string::npos)
        << e.what();
  }
}

// The method is recorded in the scattering table (skylut:multiple_scattering) and read back.
TEST(MultipleScatteringBake, TheTableRecordsItsMethod) {
  MsCase& s = ms_case();
  if (!s.skip.empty()) GTEST_SKIP() << s.skip;
  // Each component in its own file (docs/lut_format.md): the multiple component records the
  // method; the Rayleigh and Mie files hold single scattering only.
  const std::vector<lut_formats::Table> parts = lut_formats::scattering_parts(*s.approx.scattering);
  ASSERT_EQ(parts.size(), 3u);
  for (const lut_formats::Table& part : parts) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("skylut_ms_" + std::to_string(::getpid()) + "_" + lut_formats::scattering_part_file(part.meta));
    lut_formats::write_table(path, part);
    const lut_formats::Table back = lut_formats::read_table(path);
    std::filesystem::remove(path);
    EXPECT_EQ(back.meta.multiple_scattering, part.meta.multiple ? "approx" : "none");
  }
}

// The sky's irradiance on the ground facing up, from the approx tables (CPU sampler) against the
// full reference: single scattering by the converged rule plus the Monte Carlo orders >= 2 at the
// runtime's 512 nodes (1024 paths per channel each, independent seeds). Measured: multiple
// scattering is 25 % (sun 0) and 21 % (sun 75) of the green total; the reference's standard
// error at most 9.3e-4 of the total (bound 3e-3); the approx tables within 1.8 % and 4.3 %
// (bound 6 %: the approximation underestimates the radiance of long rays, docs/accuracy.md
// "Iterated orders"); single scattering alone misses 36 % (bound > 30 %).
TEST(MultipleScatteringBake, ApproxSkyIrradianceAgainstTheFullReference) {
  // Its own bake: ms_case()'s Monte Carlo of 96 view rays is not needed here.
  const atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::approx;
  generator::BakedTables approx;
  try {
    approx = generator::OpenClGenerator().bake(a, o);
  } catch (const generator::GeneratorError& e) {
    GTEST_SKIP() << "no OpenCL device: " << e.what();
  }
  const runtime_cpp::CpuSampler sampler(a, approx.transmittance, approx.scattering);
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-6});
  reference::MultipleScatteringOptions mo;
  mo.paths = 1024;
  for (double sun : {0.0, 75.0}) {
    const reference::SurfaceGeometry surface{0.0, sun, 0.0, 0.0};
    const auto single = reference::sky_irradiance(ref, surface);
    const auto multiple = reference::multiple_sky_irradiance(a, surface, mo, SKYLUT_IRRADIANCE_ZENITH_NODES,
                                                            SKYLUT_IRRADIANCE_AZIMUTH_NODES);
    const auto got = sampler.sky_irradiance(0.0, sun, 0.0, 0.0);
    double e = 0, e_single = 0, se = 0;
    for (int c = 0; c < 3; ++c) {
      const double total = single.irradiance[c] + multiple.irradiance[c];
      e = std::max(e, std::abs(got[c] - total) / total);
      e_single = std::max(e_single, std::abs(single.irradiance[c] - total) / total);
      se = std::max(se, multiple.standard_error[c] / total);
    }
    std::printf("sun %.0f: approx tables %.2e of the full sky irradiance, single alone %.2e, reference se %.1e\n", sun,
                e, e_single, se);
    EXPECT_LT(se, 3e-3) << "sun " << sun;
    EXPECT_LT(e, 6e-2) << "sun " << sun;
    EXPECT_GT(e_single, 0.3) << "sun " << sun;
  }
}

}  // namespace
