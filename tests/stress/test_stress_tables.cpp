// Stress suite, part 3: the baked tables and the CPU sampler at every parameter extreme and at
// the geometry extremes (docs/testing.md). The tables are baked in-process on OpenCL (small
// tables per parameter set, the default tables for the accuracy check); labels `stress` and
// `opencl`: every test skips with a message where no OpenCL device exists.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"
#include "skylut_math/shared_math.hpp"
#include "stress_bake.hpp"
#include "stress_tables.hpp"

namespace {
using namespace skylut;
using namespace skylut::stress;
namespace f = skylut::shared_math::f32;
namespace d = skylut::shared_math::f64;

constexpr double u = 0x1p-24;  // float32 unit roundoff

#define REQUIRE_GENERATOR() \
  if (!stress_generator().generator) GTEST_SKIP() << stress_generator().skip

class StressTables : public ::testing::TestWithParam<std::string> {};

std::string param_name(const ::testing::TestParamInfo<std::string>& p) { return p.param; }

// ---------------------------------------------------------------------------------------------
// Texels: finite, in their physical range, monotone where physics says so.
TEST_P(StressTables, TexelsFiniteInRangeAndMonotone) {
  REQUIRE_GENERATOR();
  const ParameterSet set = parameter_set(GetParam());
  const atmosphere::Atmosphere& a = set.atmosphere;
  const generator::BakeOptions o = small_bake_options();
  const generator::BakedTables b = stress_generator().generator->bake(a, o);
  ASSERT_TRUE(b.transmittance && b.scattering);
  for (const std::string& w : b.timing.warnings) std::printf("%s: generator warning: %s\n", set.name.c_str(), w.c_str());
  const lut_formats::Table& T = *b.transmittance;
  const lut_formats::Table& S = *b.scattering;
  const bool vacuum = !a.rayleigh.present && !a.mie.present;
  std::size_t checks = 0;

  // Optical depth: finite, >= 0 (a float sum of non-negative terms: exact), 0 in a vacuum.
  double tau_max = 0.0;
  for (int y = 0; y < T.meta.height(); ++y)
    for (int x = 0; x < T.meta.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = T.at(x, y, c);
        ASSERT_TRUE(std::isfinite(v)) << x << "," << y;
        EXPECT_GE(v, 0.0f) << x << "," << y;
        if (vacuum) {
          EXPECT_EQ(v, 0.0f);
        }
        tau_max = std::max(tau_max, double(v));
        ++checks;
      }

  // Along the view axis, per altitude slice: optical depth to the top grows from the zenith to
  // the horizon (sky half: the ray tilts, then dips lower), and optical depth to the ground
  // shrinks from the horizon to the nadir (ground half: the ray gets shorter at every altitude
  // it crosses). Exact physics; the texels may break it by their own error, which for these
  // float32 sums of 64 Gauss-Legendre nodes is relative (tests/test_generator.cpp measures 2e-6
  // relative on the earth): slack 1e-5 of the larger value, plus 1e-7 absolute for texels that
  // are 0 up to rounding (h = 0 ground half, vacuum). Sets the quadrature does not resolve
  // (generator warnings) are held to the same slack: monotonicity survives a poor quadrature
  // because every texel of a row uses the same rule. Measured worst: printed below.
  const int n = T.meta.size_mu / 2;
  double worst_order = 0.0;
  for (int y = 0; y < T.meta.size_r; ++y)
    for (int c = 0; c < 3; ++c) {
      // The sky half's rule needs densities that never rise with altitude: a tent layer (ozone)
      // denser above the camera than below makes the column fall past the horizontal, where the
      // ray's impact parameter shrinks (the reference itself, earth without Rayleigh, camera at
      // 7.1 km, green: tau 0.3965 at view zenith 90.6 deg, 0.3881 at 91.2 deg). The ground half's
      // rule holds for any density.
      const bool density_never_rises =
          !a.absorption.present || a.absorption.density.type != atmosphere::DensityType::tent;
      for (int x = 0; density_never_rises && x + 1 < n; ++x) {  // sky: non-decreasing
        const double lo = T.at(x, y, c), hi = T.at(x + 1, y, c);
        worst_order = std::max(worst_order, (lo - hi) / std::max(std::max(lo, hi), 1e-30));
        EXPECT_GE(hi, lo - (1e-5 * std::max(lo, hi) + 1e-7)) << "sky texel " << x << " row " << y << " channel " << c;
        ++checks;
      }
      for (int x = n; x + 1 < 2 * n; ++x) {  // ground: non-increasing
        const double hi = T.at(x, y, c), lo = T.at(x + 1, y, c);
        worst_order = std::max(worst_order, (lo - hi) / std::max(std::max(lo, hi), 1e-30));
        EXPECT_LE(lo, hi + (1e-5 * std::max(lo, hi) + 1e-7)) << "ground texel " << x << " row " << y << " channel " << c;
        ++checks;
      }
    }

  // Scattering: ln(max(S H / d, 1e-30)) with S <= beta_s d (T <= 1, density <= 1 at h >= 0, and
  // the quadrature's weights sum to the ray's length), so every texel lies in
  // [ln 1e-30, ln(beta_s H)]; an absent component holds the floor. Slack 1e-4 (the float log and
  // the float sum of 16 positive nodes: ~1e-6 relative, i.e. 1e-6 in the log; margin 100x).
  const double floor_log = std::log(double(lut_formats::kScatteringFloor));
  const double H = a.thickness_m();
  double worst_above = -INFINITY;
  for (int y = 0; y < S.meta.height(); ++y)
    for (int x = 0; x < S.meta.width(); ++x)
      for (int c = 0; c < 6; ++c) {
        const float v = S.at(x, y, c);
        ASSERT_TRUE(std::isfinite(v)) << x << "," << y << " channel " << c;
        EXPECT_GE(v, floor_log - 1e-4) << x << "," << y << " channel " << c;
        const atmosphere::ScatteringComponent& comp = c < 3 ? a.rayleigh : a.mie;
        const double beta = comp.present ? comp.scattering_per_m[c % 3] : 0.0;
        const double upper = beta > 0 ? std::log(beta * H) : floor_log;
        worst_above = std::max(worst_above, double(v) - upper);
        EXPECT_LE(v, upper + 1e-4) << x << "," << y << " channel " << c;
        ++checks;
      }
  std::printf("%s: %zu texel checks; largest optical depth %.3g; worst order violation %.2e (relative; "
              "slack 1e-5); largest scattering texel - ln(beta_s H) = %.2e (bound 1e-4)\n",
              set.name.c_str(), checks, tau_max, worst_order, worst_above);
}

// ---------------------------------------------------------------------------------------------
// The CPU sampler over the geometry grid: finite, in range, and transmittance non-increasing
// along each view ray.

TEST_P(StressTables, CpuSamplerInvariantsAtGeometryExtremes) {
  REQUIRE_GENERATOR();
  const ParameterSet set = parameter_set(GetParam());
  const atmosphere::Atmosphere& a = set.atmosphere;
  const generator::BakedTables b = stress_generator().generator->bake(a, small_bake_options());
  const runtime_cpp::CpuSampler cpu(a, b.transmittance, b.scattering);
  const std::vector<Case> grid = stress_grid(a);
  std::size_t checks = 0, rays = 0;
  double worst_fall = 0.0;
  for (const Case& c : grid) {
    SCOPED_TRACE(set.name + ": " + c.what);
    const reference::Geometry& g = c.geometry;
    const runtime_cpp::SampledSky s = cpu.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    // Exact invariants: T = exp(-tau) with tau >= 0 (the table's, and the shadow-exit step
    // clamps differences at 0), radiance = E P exp(.) (d / H) >= 0.
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_TRUE(std::isfinite(s.transmittance[ch]) && std::isfinite(s.rayleigh[ch]) &&
                  std::isfinite(s.mie[ch]) && std::isfinite(s.radiance[ch]));
      EXPECT_GE(s.transmittance[ch], 0.0);
      EXPECT_LE(s.transmittance[ch], 1.0);
      EXPECT_GE(s.rayleigh[ch], 0.0);
      EXPECT_GE(s.mie[ch], 0.0);
      EXPECT_GE(s.radiance[ch], 0.0);
      checks += 5;
      if (s.misses_atmosphere) {
        EXPECT_EQ(s.transmittance[ch], 1.0);
        EXPECT_EQ(s.radiance[ch], 0.0);
      }
    }
    EXPECT_EQ(s.altitude_clamped, g.altitude_m < 0);
    // Along the ray: the optical depth from the camera to its ray's points grows with the
    // distance (physics), so transmittance falls. From the table it is a difference of two
    // interpolated optical depths, tau(h, mu) - tau(h_t, mu_t), and may fall back by the
    // lookups' interpolation error: the slack is twice the table's own interpolation error at
    // the two points (interpolation_error(), stress_tables.hpp: second differences of the
    // texels / 8), plus float rounding. Measured worst fall / slack: printed below.
    const FloatRay ray = float_ray(a, g.altitude_m, g.view_zenith_deg);
    ASSERT_EQ(!ray.enters, s.misses_atmosphere);
    if (!ray.enters) continue;
    EXPECT_EQ(ray.ground, s.hits_ground);
    const AlongRay along = optical_depth_along(cpu, *b.transmittance, a, ray);
    for (std::size_t k = 0; k < along.tau.size(); ++k)
      for (int ch = 0; ch < 3; ++ch) {
        const float tau = along.tau[k][ch];
        ASSERT_TRUE(std::isfinite(tau));
        // Transmittance as the runtime returns it: in [0, 1].
        EXPECT_GE(std::exp(-tau), 0.0f);
        EXPECT_LE(std::exp(-tau), 1.0f);
        checks += 2;
        if (k == 0) continue;
        const double fall = double(along.tau[k - 1][ch]) - tau, slack = along_ray_slack(along, int(k), ch);
        worst_fall = std::max(worst_fall, fall / slack);
        EXPECT_LE(fall, slack) << "point " << k + 1 << " channel " << ch;
        ++checks;
      }
    ++rays;
  }
  std::printf("%s: %zu geometries (%zu rays with 8 points), %zu checks; worst fall of the optical depth along "
              "a ray / slack %.3f\n",
              set.name.c_str(), grid.size(), rays, checks, worst_fall);
}

// ---------------------------------------------------------------------------------------------
// The horizon seam. The view axis of both tables is split at the horizon and a lookup must stay
// in its ray's half. Queries at altitude-slice centres, 1e-6 rad above and below the horizon:
// - the sampled value equals the seam texel of its half up to the table's variation over the
//   sub-texel distance from the seam (`allowance`): per axis 5 t max_j |texel(seam +- j) -
//   texel(seam)|, j = 1..3 inside the half, with t the query's distance from the texel centre in
//   texels (from the shared float mapping, exactly the sampler's coordinates, plus 4 n u for
//   the rounding of the texture coordinate); 5 bounds the sum of the derivatives of the other
//   basis functions at a node for bilinear (1) and for the 4-point cubic Lagrange stencil kept
//   inside the half (3 + 3/2 + 1/3); plus 16 u of the stencil's largest value for the filter's
//   own arithmetic. A lookup that mixes the halves misses this by the physical jump.
// - the jump between the two sides against the reference's: |J_lut - J_ref| <= e_sky +
//   e_ground + allowances + r_sky + r_ground, where e is the seam texel's own error (texel
//   against the reference at its centre) and r the reference's change between the texel centre
//   and the query. For the transmittance the seam texels' own error is also bounded on the
//   sets the quadrature resolves (below).

struct AxisOffset {
  double t = 0, delta = 0;  // distance from the texel centre (texels), max neighbour difference
};
double allowance(std::initializer_list<AxisOffset> axes, double largest) {
  double a = 16 * u * largest;
  for (const AxisOffset& x : axes) a += 5.0 * x.t * x.delta;
  return a;
}

TEST_P(StressTables, HorizonSeamHasNoJumpBeyondTheTablesError) {
  REQUIRE_GENERATOR();
  const ParameterSet set = parameter_set(GetParam());
  const atmosphere::Atmosphere& a = set.atmosphere;
  const generator::BakeOptions o = small_bake_options();
  const generator::BakedTables b = stress_generator().generator->bake(a, o);
  const bool resolved = b.timing.warnings.empty();
  const runtime_cpp::CpuSampler cpu(a, b.transmittance, b.scattering);
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-8});
  const double R = a.bottom_radius_m, H = a.thickness_m();
  const float Rf = float(R), Hf = float(H);
  constexpr double kDelta = 1e-6;  // rad from the horizon
  std::size_t checks = 0;
  double worst_ratio = 0.0, worst_texel_error = 0.0, worst_jump_ratio = 0.0;

  auto tau_ref = [&](double h, double mu, double length, int c) {
    const reference::ColumnDensity col = ref.column_density(h, mu, length);
    return (a.rayleigh.present ? a.rayleigh.extinction_per_m[c] * col.rayleigh_m : 0.0) +
           (a.mie.present ? a.mie.extinction_per_m[c] * col.mie_m : 0.0) +
           (a.absorption.present ? a.absorption.extinction_per_m[c] * col.absorption_m : 0.0);  // ozone
  };

  // --- transmittance ---
  {
    const lut_formats::Table& T = *b.transmittance;
    const int nmu = T.meta.size_mu, nr = T.meta.size_r, n = nmu / 2;
    const auto rows = lut_formats::view_texels(a, nr, nmu);
    for (int ir = 0; ir < nr; ++ir) {
      const double h = rows[std::size_t(ir) * nmu].altitude_m;
      const float hf = float(h);
      const double theta_h = std::acos(horizon_mu(R, h));
      double lut_side[2][3], texel_side[2][3], e_side[2][3], r_side[2][3], ref_query[2][3], allow_side[2][3];
      for (int side = 0; side < 2; ++side) {  // 0 sky, 1 ground
        const bool ground = side == 1;
        SCOPED_TRACE(set.name + " transmittance slice " + std::to_string(ir) + (ground ? " ground" : " sky"));
        const double mu = std::cos(theta_h + (ground ? kDelta : -kDelta));
        const float muf = float(mu);
        ASSERT_EQ(f::skylut_ray_hits_ground(Rf, hf, muf), ground) << "the query must be on its side in float";
        const int seam = ground ? n : n - 1, step = ground ? 1 : -1;
        const float x_mu = ground ? f::skylut_x_mu_ground(Rf, hf, muf) : f::skylut_x_mu_sky(Rf, Hf, hf, muf);
        const double t_mu = (ground ? double(x_mu) : 1.0 - double(x_mu)) * (n - 1) + 4 * n * u;
        const double t_r = std::abs(double(f::skylut_x_r(Rf, Hf, hf)) * (nr - 1) - ir) + 4 * nr * u;
        const auto lut = cpu.optical_depth(hf, muf, ground);
        const lut_formats::ViewTexel& tx = rows[std::size_t(ir) * nmu + seam];
        const double length_q = ground ? d::skylut_distance_to_ground(R, h, double(muf))
                                       : d::skylut_distance_to_top(R, H, h, double(muf));
        for (int c = 0; c < 3; ++c) {
          const double texel = T.at(seam, ir, c);
          double d_mu = 0, d_r = 0, largest = std::abs(texel);
          for (int j = 1; j <= 3; ++j) {
            const int x = seam + step * j;
            if (x >= (ground ? n : 0) && x < (ground ? 2 * n : n)) {
              d_mu = std::max(d_mu, std::abs(T.at(x, ir, c) - texel));
              largest = std::max(largest, double(std::abs(T.at(x, ir, c))));
            }
            for (int y : {ir - j, ir + j})
              if (y >= 0 && y < nr) {
                d_r = std::max(d_r, std::abs(T.at(seam, y, c) - texel));
                largest = std::max(largest, double(std::abs(T.at(seam, y, c))));
              }
          }
          const double allow = allowance({{t_mu, d_mu}, {t_r, d_r}}, largest);
          const double diff = std::abs(lut[c] - texel);
          worst_ratio = std::max(worst_ratio, allow > 0 ? diff / allow : (diff > 0 ? INFINITY : 0.0));
          EXPECT_LE(diff, allow) << "channel " << c << ": sampled " << lut[c] << ", seam texel " << texel
                                 << " (t_mu " << t_mu << ", t_r " << t_r << ")";
          ++checks;
          lut_side[side][c] = lut[c];
          texel_side[side][c] = texel;
          allow_side[side][c] = allow;
          const double ref_texel = tau_ref(tx.altitude_m, tx.mu, tx.length_m, c);
          ref_query[side][c] = tau_ref(h, double(muf), length_q, c);
          e_side[side][c] = std::abs(texel - ref_texel);
          r_side[side][c] = std::abs(ref_query[side][c] - ref_texel);
          // The seam texels' own error: tests/test_generator.cpp bounds the earth's texels by 1e-4
          // absolute (float32 sums, measured 2e-6 relative): here 1e-4 + 5e-6 relative, for the
          // sets the quadrature resolves (larger planets have longer grazing rays).
          worst_texel_error = std::max(worst_texel_error, e_side[side][c] / (1e-4 + 5e-6 * std::abs(ref_texel)));
          if (resolved) {
            EXPECT_LE(e_side[side][c], 1e-4 + 5e-6 * std::abs(ref_texel)) << "channel " << c;
          }
        }
      }
      for (int c = 0; c < 3; ++c) {
        const double j_lut = lut_side[0][c] - lut_side[1][c];
        const double j_ref = ref_query[0][c] - ref_query[1][c];
        const double bound = e_side[0][c] + e_side[1][c] + allow_side[0][c] + allow_side[1][c] + r_side[0][c] +
                             r_side[1][c] + 1e-12;
        worst_jump_ratio = std::max(worst_jump_ratio, std::abs(j_lut - j_ref) / bound);
        EXPECT_LE(std::abs(j_lut - j_ref), bound) << set.name << " slice " << ir << " channel " << c;
        ++checks;
        (void)texel_side;
      }
    }
  }

  // --- scattering --- (ln values; decoded zeros compared as the floor of a decoded value)
  {
    const lut_formats::Table& S = *b.scattering;
    const int nr = S.meta.size_r, nmu = S.meta.size_mu, nms = S.meta.size_mu_s, nnu = S.meta.size_nu;
    const int n = nmu / 2, width = nms * nnu;
    const auto rows = lut_formats::view_texels(a, nr, nmu);
    const auto mus = lut_formats::scattering_mu_s(a, nr, nms);
    for (int ir = 0; ir < nr; ++ir) {
      const double h = rows[std::size_t(ir) * nmu].altitude_m;
      const float hf = float(h);
      const double theta_h = std::acos(horizon_mu(R, h));
      for (int is : {1, nms - 1})
        for (int k : {0, nnu - 1})
          for (int side = 0; side < 2; ++side) {
            const bool ground = side == 1;
            SCOPED_TRACE(set.name + " scattering slice " + std::to_string(ir) + " mu_s " + std::to_string(is) +
                         " nu " + std::to_string(k) + (ground ? " ground" : " sky"));
            const float muf = float(std::cos(theta_h + (ground ? kDelta : -kDelta)));
            ASSERT_EQ(f::skylut_ray_hits_ground(Rf, hf, muf), ground);
            const float dist = ground ? f::skylut_distance_to_ground(Rf, hf, muf) : f::skylut_distance_to_top(Rf, Hf, hf, muf);
            if (!(dist > 0.0f)) continue;  // h = 0, ground: a ray of length 0 holds no scattering
            const float musf = float(mus[std::size_t(ir) * nms + is]);
            const float nuf = float(d::skylut_nu_from_x(double(muf), double(musf), double(k) / (nnu - 1)));
            std::array<float, 3> ray{}, mie{};
            cpu.scattering(hf, muf, musf, nuf, ground, ray, mie);
            const float x_mu = ground ? f::skylut_x_mu_ground(Rf, hf, muf) : f::skylut_x_mu_sky(Rf, Hf, hf, muf);
            const double t_mu = (ground ? double(x_mu) : 1.0 - double(x_mu)) * (n - 1) + 4 * n * u;
            const double t_r = std::abs(double(f::skylut_x_r(Rf, Hf, hf)) * (nr - 1) - ir) + 4 * nr * u;
            const double t_ms =
                std::abs(double(f::skylut_x_mu_s(Rf, Hf, hf, musf)) * (nms - 1) - is) + 4 * width * u;
            const double t_nu = std::abs(double(f::skylut_x_nu(muf, musf, nuf)) * (nnu - 1) - k) + 4 * nnu * u;
            const int seam = ground ? n : n - 1, step = ground ? 1 : -1;
            auto texel = [&](int i_nu, int i_ms, int i_mu, int i_r, int c) {
              return double(S.at(i_nu * nms + i_ms, i_r * nmu + i_mu, c));
            };
            const float scale = dist / Hf;
            for (int c = 0; c < 6; ++c) {
              const double v = texel(k, is, seam, ir, c);
              double d_mu = 0, d_r = 0, d_ms = 0, d_nu = 0, largest = std::abs(v);
              for (int j = 1; j <= 3; ++j) {
                const int x = seam + step * j;
                auto upd = [&](double& dd, double w) {
                  dd = std::max(dd, std::abs(w - v));
                  largest = std::max(largest, std::abs(w));
                };
                if (x >= (ground ? n : 0) && x < (ground ? 2 * n : n)) upd(d_mu, texel(k, is, x, ir, c));
                for (int y : {ir - j, ir + j})
                  if (y >= 0 && y < nr) upd(d_r, texel(k, is, seam, y, c));
                for (int y : {is - j, is + j})
                  if (y >= 0 && y < nms) upd(d_ms, texel(k, y, seam, ir, c));
                for (int y : {k - j, k + j})
                  if (y >= 0 && y < nnu) upd(d_nu, texel(y, is, seam, ir, c));
              }
              // 4u more in the log for the sampler's exp and its d / H factor, undone here.
              const double allow =
                  allowance({{t_mu, d_mu}, {t_r, d_r}, {t_ms, d_ms}, {t_nu, d_nu}}, largest) + 4 * u;
              const float value = c < 3 ? ray[c] : mie[c - 3];
              if (value == 0.0f) {  // decoded below 1e-25: the filtered log was below ln 1e-25
                EXPECT_LE(v, std::log(lut_formats::kScatteringZero) + allow) << "component channel " << c;
              } else {
                const double log_lut = std::log(double(value) / double(scale));
                const double diff = std::abs(log_lut - v);
                worst_ratio = std::max(worst_ratio, diff / allow);
                EXPECT_LE(diff, allow) << "component channel " << c << ": sampled ln " << log_lut << ", seam texel "
                                       << v;
              }
              ++checks;
            }
          }
    }
  }
  std::printf("%s: %zu seam checks; worst |sampled - seam texel| / allowance %.3f; worst jump error / bound "
              "%.3f; worst seam transmittance texel error / (1e-4 + 5e-6 tau) %.3f%s\n",
              set.name.c_str(), checks, worst_ratio, worst_jump_ratio, worst_texel_error,
              resolved ? "" : " (not asserted: generator warnings)");
}

INSTANTIATE_TEST_SUITE_P(Sets, StressTables, ::testing::ValuesIn(parameter_set_names()), param_name);

// ---------------------------------------------------------------------------------------------
// The default earth tables against the double reference over the geometry grid, within their
// documented error (docs/accuracy.md, measured over the 10,000-geometry accuracy set, and
// quoted here):
constexpr double kDocTransmittanceMax = 8.8e-4;  // max 8.7e-4 relative (cubic filter, the default)
constexpr double kDocSunUpMax = 0.062;           // radiance with the sun up: max 6.1 %
constexpr double kDocAllSunsMax = 0.40;          // all suns, relative to max(ref, 1e-4 x noon): max 40 %
// The reference is evaluated at the sampler's own float inputs (the cosines rounded to float,
// and for a camera above the top at the sampler's float entry point), as docs/accuracy.md's
// "reference at float inputs"; the float entry point itself is held to its rounding bound by
// test_stress_shared_math.cpp. At the extremes a result can be ill-conditioned in the inputs:
// at a tangent a last-bit change of mu switches the ray between sky and ground (the sampler's
// ground decision has a rounding band of 8u relative, test_stress_shared_math.cpp), at the
// terminator mu_s switches the camera between lit and shadowed. A cosine that an engine
// computes from float32 unit vectors carries up to gamma_3 ~ 3u absolute error, so each bound
// adds the reference's own spread over mu +- 8u and mu_s +- 8u (absolute): the change no
// float32 path can resolve. With the sun within one sun-axis texel of the lookup altitude's
// horizon (the terminator, which the random accuracy set rarely comes near: measured 800 x the
// floor at 1 mm looking away from a sun 3.6" above the local horizon, where the reference's lit
// stretch of the ray shrinks to metres and the table filters towards the lit sun texel) no
// relative bound holds; there the check is what the log-domain filter guarantees: the sampled
// radiance lies between 0 and the brightest reference radiance over the rounding neighbourhood
// and one sun texel higher, plus the sun-up error and the floor.

TEST(StressTablesEarth, DefaultTablesWithinDocumentedErrorAtGeometryExtremes) {
  REQUIRE_GENERATOR();
  const atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
  const generator::BakedTables b = stress_generator().generator->bake(a, generator::BakeOptions{});
  const runtime_cpp::CpuSampler cpu(a, b.transmittance, b.scattering);
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-6});
  const float R = float(a.bottom_radius_m), H = float(a.thickness_m());
  const std::vector<Case> grid = stress_grid(a);
  // The sampler's float inputs per case (CpuSampler::sample's steps), as reference geometries:
  // the case itself, then mu and mu_s moved by +-8u, then the sun one sun texel above the
  // lookup altitude's horizon (when higher than the case's sun).
  std::vector<reference::Geometry> geometries;
  std::vector<std::size_t> first;  // index of each case's 6 geometries, or npos: misses
  std::vector<bool> near_terminator;
  const int n_mu_s = b.scattering->meta.size_mu_s;
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  for (const Case& c : grid) {
    const reference::Geometry& g = c.geometry;
    float h = std::max(float(g.altitude_m), 0.0f), mu = float(c.mu()), mu_s = float(c.mu_s());
    const float nu = float(c.nu());
    if (h > H) {
      const float t_in = f::skylut_distance_to_top_from_outside(R, H, h, mu);
      if (t_in < 0) {
        first.push_back(kNone);
        near_terminator.push_back(false);
        continue;
      }
      const float r = R + h, r_in = f::skylut_radius_along_ray(R, h, mu, t_in);
      mu_s = f::skylut_zenith_cosine_along_ray(r, mu_s, nu, t_in, r_in);
      mu = f::skylut_zenith_cosine_along_ray(r, mu, 1.0f, t_in, r_in);
      h = H;
    }
    first.push_back(geometries.size());
    for (auto [dm, ds] : {std::pair{0.0, 0.0}, {8 * u, 0.0}, {-8 * u, 0.0}, {0.0, 8 * u}, {0.0, -8 * u}}) {
      const double m = std::clamp(double(mu) + dm, -1.0, 1.0), ms = std::clamp(double(mu_s) + ds, -1.0, 1.0);
      const lut_formats::TexelAngles t = lut_formats::texel_angles(h, m, ms, std::clamp(double(nu), -1.0, 1.0));
      geometries.push_back({t.altitude_m, t.view_zenith_deg, t.sun_zenith_deg, t.azimuth_deg});
    }
    const double mu_h = d::skylut_horizon_mu(R, h);
    const double mu_s1 = d::skylut_mu_s_from_x(R, H, h, 1.0 / (n_mu_s - 1));
    near_terminator.push_back(std::abs(double(mu_s) - mu_h) < mu_s1 - mu_h);
    reference::Geometry up = geometries[first.back()];
    up.sun_zenith_deg = std::min(up.sun_zenith_deg, degrees(std::acos(mu_s1)));
    geometries.push_back(up);
  }
  const std::vector<reference::SkySample> want = reference::evaluate_batch(ref, geometries);
  const reference::SkySample noon = ref.evaluate(reference::Geometry{0, 0, 0, 0});
  std::vector<double> et, ea;
  double worst_t = 0, worst_day = 0, worst_all = 0, worst_terminator = 0;
  std::string at_t, at_day, at_all;
  std::size_t excluded_by_spread = 0, terminator_cases = 0, corner_cases = 0;
  double worst_corner = 0;
  const double first_slice_m = lut_formats::view_texels(a, b.scattering->meta.size_r, b.scattering->meta.size_mu)
                                   [std::size_t(b.scattering->meta.size_mu)].altitude_m;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Case& c = grid[i];
    SCOPED_TRACE(c.what);
    const reference::Geometry& g = c.geometry;
    const runtime_cpp::SampledSky s = cpu.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    if (first[i] == kNone) {
      EXPECT_TRUE(s.misses_atmosphere);
      continue;
    }
    const reference::SkySample& r = want[first[i]];
    double e_t = 0, e_l = 0, spread_t = 0, spread_l = 0, above = -INFINITY;
    for (int ch = 0; ch < 3; ++ch) {
      // Terminator: 0 <= L <= (1 + sun-up error) max(L over the rounding neighbourhood and one
      // sun texel up) + floor.
      double bright = 0;
      for (std::size_t k = 0; k < 6; ++k) bright = std::max(bright, want[first[i] + k].radiance[ch]);
      above = std::max(above, (s.radiance[ch] - ((1 + kDocSunUpMax) * bright + 1e-4 * noon.radiance[ch])) /
                                  (1e-4 * noon.radiance[ch]));
      const double floor_l = 1e-4 * noon.radiance[ch];
      if (r.transmittance[ch] > 0) e_t = std::max(e_t, std::abs(s.transmittance[ch] - r.transmittance[ch]) / r.transmittance[ch]);
      e_l = std::max(e_l, std::abs(s.radiance[ch] - r.radiance[ch]) / std::max(r.radiance[ch], floor_l));
      for (std::size_t k = 1; k < 5; ++k) {
        const reference::SkySample& p = want[first[i] + k];
        if (r.transmittance[ch] > 0)
          spread_t = std::max(spread_t, std::abs(p.transmittance[ch] - r.transmittance[ch]) / r.transmittance[ch]);
        spread_l = std::max(spread_l, std::abs(p.radiance[ch] - r.radiance[ch]) / std::max(r.radiance[ch], floor_l));
      }
    }
    if (spread_t > kDocTransmittanceMax || spread_l > kDocSunUpMax) ++excluded_by_spread;
    et.push_back(e_t);
    ea.push_back(e_l);
    const bool terminator = near_terminator[i];
    const bool sun_up = g.sun_zenith_deg < 90.0 && !terminator;
    if (e_t - spread_t > worst_t) worst_t = e_t - spread_t, at_t = c.what;
    EXPECT_LE(e_t, kDocTransmittanceMax + spread_t) << "transmittance";
    // The ground-tangent corner (reported, docs/testing.md "Findings"): a camera between the
    // ground and the first altitude slice, looking along its horizon away from a sun on its
    // horizon. The h = 0 slice holds the tie geometry (horizontal ray, sun on the horizon
    // behind: every sun ray grazes the ground at the camera, lit by the tangent convention),
    // whose value is not the limit h -> 0+ (dark: only the stretch before the tangent point is
    // lit), so lookups from just above the ground filter towards a lit texel: 400-800 x the
    // reference at 1 mm. Checked by the disabled test below; counted, not asserted here.
    const bool corner = terminator && g.altitude_m > 0.0 && g.altitude_m < first_slice_m && c.nu() < 0.0 &&
                        c.what.find("view=horizon") != std::string::npos;
    if (corner) {
      ++corner_cases;
      worst_corner = std::max(worst_corner, above);
    } else if (terminator) {
      ++terminator_cases;
      worst_terminator = std::max(worst_terminator, above);
      EXPECT_LE(above, 0.0) << "radiance, sun within a sun texel of the horizon: above the brighter neighbour: sampled "
                            << s.radiance[0] << " reference " << r.radiance[0] << " one texel up "
                            << want[first[i] + 5].radiance[0] << " (red)";
    } else if (sun_up) {
      if (e_l - spread_l > worst_day) worst_day = e_l - spread_l, at_day = c.what;
      EXPECT_LE(e_l, kDocSunUpMax + spread_l) << "radiance, sun up";
    } else {
      if (e_l - spread_l > worst_all) worst_all = e_l - spread_l, at_all = c.what;
      // The twilight march evaluates the ray in float at its nodes, each with the input rounding
      // that the spread measures: measured 6e-5 of the spread beyond it (h = 1 mm, grazing
      // views, spread 2.8e4); bound 1e-3 of the spread.
      EXPECT_LE(e_l, kDocAllSunsMax + spread_l * (1.0 + 1e-3)) << "radiance, sun low or down";
    }
  }
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
  };
  std::printf("earth default tables, %zu extreme geometries (%zu reference evaluations): T median %.2e p99 %.2e; "
              "L (floor 1e-4 x noon) median %.3f%% p99 %.2f%%; %zu cases ill-conditioned beyond the documented "
              "error under float input rounding. Worst beyond the spread: T %.2e (%s), L sun up %.2f%% (%s), "
              "L sun low %.2f%% (%s); %zu cases near the terminator, worst excess over the bright neighbour %.2f floors; "
              "%zu at the ground-tangent corner (not asserted), worst excess %.0f floors\n",
              grid.size(), geometries.size(), pct(et, 0.5), pct(et, 0.99), 100 * pct(ea, 0.5), 100 * pct(ea, 0.99),
              excluded_by_spread, worst_t, at_t.c_str(), 100 * worst_day, at_day.c_str(), 100 * worst_all,
              at_all.c_str(), terminator_cases, worst_terminator, corner_cases, worst_corner);
}

// The ground-tangent corner (docs/testing.md "Findings"): from 1 mm, looking along the
// horizon away from a sun 3.6" above the local horizon, only the first ~113 m of the ray (up
// to its tangent point) are lit, and the reference is 5.1e-6 (red). The h = 0 altitude slice
// used to hold the tie geometry (a ray exactly on the shadow cylinder's surface) as lit, and
// the tables gave 3.8e-3, 750x the reference; the tie now counts as shadow, the limit h -> 0+
// (skylut_shadow_bound), and the tables give 0. What is asserted: never brighter than the
// reference by more than the documented all-suns bound (40 % of max(reference, 1e-4 x noon),
// docs/accuracy.md), and not negative. The remaining error is the reference itself (a 113 m
// lit segment that no altitude slice resolves: 100 % of it, 2.1 floors in red, measured), and
// is printed, not asserted.
TEST(StressTablesEarth, GroundTangentCornerIsNotLit) {
  REQUIRE_GENERATOR();
  const atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
  const generator::BakedTables b = stress_generator().generator->bake(a, generator::BakeOptions{});
  const runtime_cpp::CpuSampler cpu(a, b.transmittance, b.scattering);
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-8});
  const double h = 1e-3, vz = degrees(std::acos(horizon_mu(a.bottom_radius_m, h))) - degrees(1e-6);
  const reference::SkySample r = ref.evaluate(reference::Geometry{h, vz, 90.0, 180.0});
  const runtime_cpp::SampledSky s = cpu.sample(h, vz, 90.0, 180.0);
  const reference::SkySample noon = ref.evaluate(reference::Geometry{0, 0, 0, 0});
  for (int c = 0; c < 3; ++c) {
    const double floor = 1e-4 * noon.radiance[c];
    EXPECT_GE(s.radiance[c], 0.0) << "channel " << c;
    EXPECT_LE(s.radiance[c] - r.radiance[c], 0.4 * std::max(r.radiance[c], floor))
        << "channel " << c << ": sampled " << s.radiance[c] << ", reference " << r.radiance[c];
    std::printf("ground-tangent corner, channel %d: sampled %.3e, reference %.3e, floor %.3e (error %.2f floors)\n",
                c, s.radiance[c], r.radiance[c], floor, std::abs(s.radiance[c] - r.radiance[c]) / floor);
  }
}

}  // namespace
