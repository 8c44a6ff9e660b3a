// The OpenCL generator against the reference at texel centres (label `opencl`; skipped with a
// message where no OpenCL device exists).
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "skylut/generator/generator.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
namespace d = skylut::shared_math::f64;

std::unique_ptr<generator::OpenClGenerator> make_generator() {
  if (generator::list_opencl_devices().empty()) return nullptr;
  return std::make_unique<generator::OpenClGenerator>();
}

#define REQUIRE_OPENCL(gen)                                                              \
  auto gen = make_generator();                                                           \
  if (!gen) GTEST_SKIP() << "no OpenCL device (install pocl-opencl-icd); generator not tested"

reference::Geometry texel_geometry(double h, double mu, double mu_s, double nu) {
  const lut_formats::TexelAngles t = lut_formats::texel_angles(h, mu, mu_s, nu);
  return {t.altitude_m, t.view_zenith_deg, t.sun_zenith_deg, t.azimuth_deg};
}

// A small earth bake at the test's node count and what comparing it needs.
// earth-single: the tolerances below were measured on its smooth (exponential) profiles; the
// ozone layer's tables are measured in tests/test_absorption_runtime.cpp.
struct SmallBake {
  atmosphere::Atmosphere atm = atmosphere::preset_atmosphere("earth-single");
  generator::BakeOptions options;
  generator::BakedTables baked;
  std::vector<lut_formats::ViewTexel> rows;
  std::vector<double> mu_s;
  SmallBake(const generator::OpenClGenerator& gen, int size_r, int size_mu, int size_mu_s, int size_nu,
            int samples) {
    options.scattering_size_r = size_r;  // default transmittance table
    options.scattering_size_mu = size_mu;
    options.scattering_size_mu_s = size_mu_s;
    options.scattering_size_nu = size_nu;
    options.scattering_samples = samples;
    baked = gen.bake(atm, options);
    rows = lut_formats::view_texels(atm, size_r, size_mu);
    mu_s = lut_formats::scattering_mu_s(atm, size_r, size_mu_s);  // per (i_r, i_mu_s): mapping version 2
  }
  // The texel as S H / d from the reference's Rayleigh radiance (phase removed).
  double want_rayleigh(const reference::SkySample& r, double nu, double length, int c) const {
    const double phase = 3.0 / (16 * std::numbers::pi) * (1 + nu * nu);
    return r.rayleigh[c] / phase * atm.thickness_m() / length;
  }
  double texel(int x, int y, int c) const { return std::exp(double(baked.scattering->at(x, y, c))); }
};

// Texels at their centres against the reference (tolerance 1e-9) at the same geometry. What
// remains is the generator's own error: its quadrature, float32 arithmetic, and the bilinear
// sun-transmittance lookup, which dominates near the horizon at sunset. Measured on this
// sample (536 values; mapping version 2, whose sun texels crowd at each altitude's horizon):
// 16 nodes (the default) median 3.3e-5, p99 3.5e-3, max 9.6e-3; 24 nodes median 3.1e-5,
// p99 6.4e-4, max 2.3e-3; 64 nodes max 5.7e-4 (version 1: 432 values, 16 nodes max 5.5e-3).
// Bounds: median 5e-5; max 1e-2 at 16 nodes, 5e-3 above. (The tables' interpolation error is larger still:
// docs/accuracy.md.)
class GeneratorSamples : public ::testing::TestWithParam<int> {};
INSTANTIATE_TEST_SUITE_P(Nodes, GeneratorSamples, ::testing::Values(16, 24, 64));

TEST_P(GeneratorSamples, TexelsMatchReference) {
  REQUIRE_OPENCL(gen);
  const SmallBake b(*gen, 8, 32, 8, 4, GetParam());
  const atmosphere::Atmosphere& atm = b.atm;
  const generator::BakeOptions& o = b.options;
  const reference::ReferenceIntegrator ref(atm, reference::ReferenceOptions{1e-9});
  const auto& rows = b.rows;
  const auto& mus = b.mu_s;
  std::vector<double> errors;
  for (int i_r = 0; i_r < o.scattering_size_r; i_r += 3)
    for (int i_mu = 0; i_mu < o.scattering_size_mu; i_mu += 5)
      for (int i_mus = 0; i_mus < o.scattering_size_mu_s; i_mus += 3)
        for (int i_nu = 0; i_nu < o.scattering_size_nu; ++i_nu) {
          const auto& row = rows[i_r * o.scattering_size_mu + i_mu];
          const double length =
              row.hits_ground ? d::skylut_distance_to_ground(atm.bottom_radius_m, row.altitude_m, row.mu)
                              : d::skylut_distance_to_top(atm.bottom_radius_m, atm.thickness_m(), row.altitude_m, row.mu);
          if (length <= 0.0) continue;  // the limit texels are checked in the CLI accuracy tests
          // The horizon view towards a sun on the same horizon (nu = 1) runs along the shadow's
          // boundary (cylinder quadratic q0 = 0 exactly): float rounding of mu_s puts the part
          // before the tangent point on either side (measured: generator half the reference's
          // value), a set of measure zero between texels that are well-conditioned.
          if (i_mus == 0 && !row.hits_ground && i_mu == o.scattering_size_mu / 2 - 1 &&
              i_nu == o.scattering_size_nu - 1)
            continue;
          const double mu_s = mus[i_r * o.scattering_size_mu_s + i_mus];
          const double nu = lut_formats::scattering_nu(i_nu, o.scattering_size_nu, row.mu, mu_s);
          const auto r = ref.evaluate(texel_geometry(row.altitude_m, row.mu, mu_s, nu));
          const int x = i_nu * o.scattering_size_mu_s + i_mus, y = i_r * o.scattering_size_mu + i_mu;
          for (int c = 0; c < 3; ++c) {
            const double want = b.want_rayleigh(r, nu, length, c);
            if (want < 1e-12) continue;  // fully shadowed: exact zeros on both sides
            errors.push_back(std::abs(b.texel(x, y, c) - want) / want);
          }
        }
  ASSERT_GT(errors.size(), 200u);
  std::sort(errors.begin(), errors.end());
  EXPECT_LE(errors[errors.size() / 2], 5e-5);
  EXPECT_LE(errors.back(), GetParam() <= 16 ? 1e-2 : 5e-3);
}

// Rays whose perigee lies just after the camera (sky rays looking slightly down) get the most
// segments per ray; at 64 nodes they once overflowed the per-row node buffer and lost their
// far end (texels 30-70 % low). Every such texel of a small table, against the reference;
// bound as in TexelsMatchReference.
TEST_P(GeneratorSamples, RaysCutNearTheirStartKeepTheirFarEnd) {
  REQUIRE_OPENCL(gen);
  const SmallBake b(*gen, 6, 64, 4, 2, GetParam());
  const atmosphere::Atmosphere& atm = b.atm;
  const generator::BakeOptions& o = b.options;
  const reference::ReferenceIntegrator ref(atm, reference::ReferenceOptions{1e-9});
  const auto& rows = b.rows;
  const auto& mus = b.mu_s;
  int checked = 0;
  for (int y = 0; y < o.scattering_size_r * o.scattering_size_mu; ++y) {
    const auto& row = rows[y];
    const double t_p = -(atm.bottom_radius_m + row.altitude_m) * row.mu;
    if (row.hits_ground || !(t_p > 0.0 && t_p < 0.25 * row.length_m)) continue;
    // The horizon texel itself is tangent to the ground: the reference may classify it
    // either way by rounding (why tables pass the ground flag), so it is not compared here.
    if (y % o.scattering_size_mu == o.scattering_size_mu / 2 - 1) continue;
    const int i_mus = 3, i_nu = 1;  // sun at the zenith: no shadow, the shared-node path
    const double mu_s = mus[(y / o.scattering_size_mu) * o.scattering_size_mu_s + i_mus];
    const double nu = lut_formats::scattering_nu(i_nu, o.scattering_size_nu, row.mu, mu_s);
    const auto r = ref.evaluate(texel_geometry(row.altitude_m, row.mu, mu_s, nu));
    const int x = i_nu * o.scattering_size_mu_s + i_mus;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(b.texel(x, y, c) / b.want_rayleigh(r, nu, row.length_m, c), 1.0, 5e-3)
          << "row " << y << " channel " << c;
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

TEST(Generator, TransmittanceTexelsMatchReference) {
  REQUIRE_OPENCL(gen);
  const atmosphere::Atmosphere atm = atmosphere::preset_atmosphere("earth");
  generator::BakeOptions o;
  o.scattering = false;
  o.transmittance_size_mu = 64;
  o.transmittance_size_r = 16;
  const auto baked = gen->bake(atm, o);
  const reference::ReferenceIntegrator ref(atm, reference::ReferenceOptions{1e-10});
  const auto texels = lut_formats::view_texels(atm, o.transmittance_size_r, o.transmittance_size_mu);
  double worst = 0.0;
  for (int y = 0; y < o.transmittance_size_r; ++y)
    for (int x = 0; x < o.transmittance_size_mu; ++x) {
      const auto& t = texels[y * o.transmittance_size_mu + x];
      const double length =
          t.hits_ground ? d::skylut_distance_to_ground(atm.bottom_radius_m, t.altitude_m, t.mu)
                        : d::skylut_distance_to_top(atm.bottom_radius_m, atm.thickness_m(), t.altitude_m, t.mu);
      const auto col = ref.column_density(t.altitude_m, t.mu, length);
      for (int c = 0; c < 3; ++c) {
        const double want = atm.rayleigh.extinction_per_m[c] * col.rayleigh_m +
                            atm.mie.extinction_per_m[c] * col.mie_m +
                            atm.absorption.extinction_per_m[c] * col.absorption_m;  // ozone
        worst = std::max(worst, std::abs(baked.transmittance->at(x, y, c) - want));
      }
    }
  // Absolute optical-depth error = relative transmittance error. Float32 sums of 64 nodes on
  // values up to ~20 (grazing blue): measured max 4e-5 absolute (2e-6 relative); bound 1e-4.
  EXPECT_LE(worst, 1e-4);
}

}  // namespace
