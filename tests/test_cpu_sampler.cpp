// The CPU sampler on synthetic tables (no OpenCL): each texel holds a value that encodes its
// own indices, so sampling at a texel centre (geometry from the inverse mappings) must return
// exactly that texel — forward mapping, packing, half selection and filtering agree with the
// spec — and between centres the filter must interpolate linearly (exact weights) or with
// 8-bit weights (error <= half a 1/256 step per axis); the transmittance table's cubic filter
// must reproduce cubics, stay inside the ray's half and return texels at their centres.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
using lut_formats::Table;
using lut_formats::TableKind;

atmosphere::Atmosphere earth() { return atmosphere::preset_atmosphere("earth"); }

lut_formats::TableMetadata meta(const atmosphere::Atmosphere& a, TableKind kind) {
  lut_formats::TableMetadata m;
  m.kind = kind;
  m.bottom_radius_m = a.bottom_radius_m;
  m.top_radius_m = a.top_radius_m;
  return m;
}

// Transmittance: tau = x + 1000 y + 0.25 c (x view texel, y altitude texel).
Table transmittance(const atmosphere::Atmosphere& a, int size_mu, int size_r) {
  Table t;
  t.meta = meta(a, TableKind::transmittance);
  t.meta.size_mu = size_mu;
  t.meta.size_r = size_r;
  for (int y = 0; y < size_r; ++y)
    for (int x = 0; x < size_mu; ++x)
      for (int c = 0; c < 3; ++c) t.pixels.push_back(float(x + 1000 * y) * 1e-3f + 0.25f * float(c));
  return t;
}

TEST(CpuSampler, TransmittanceTexelCentresReturnTheirTexel) {
  const atmosphere::Atmosphere a = earth();
  const int W = 16, Hh = 8;
  const runtime_cpp::CpuSampler s(a, transmittance(a, W, Hh), std::nullopt);
  const auto texels = lut_formats::view_texels(a, Hh, W);
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x) {
      const auto& t = texels[y * W + x];
      // At h = 0 every ground ray has length 0: the spec maps the whole ground half there to
      // its first texel (x = 0), so those texels are equivalent and not compared.
      if (t.altitude_m == 0.0 && t.hits_ground) continue;
      const auto tau = s.optical_depth(float(t.altitude_m), float(t.mu), t.hits_ground);
      // float32 coordinates land near the centre: value slope 1e-3 per texel in x and 1 per
      // texel in y; measured max deviation 2.8e-6; bound 1e-4.
      EXPECT_NEAR(tau[0], (x + 1000 * y) * 1e-3, 1e-4) << x << "," << y;
      EXPECT_NEAR(tau[2] - tau[0], 0.5, 1e-6);
    }
}

TEST(CpuSampler, TransmittanceHalvesNeverMix) {
  // tau = the view texel index x in every row: the sampled value is the filtered x. Just above
  // and below the horizon the lookup stays in its own half: sky x <= W/2 - 1, ground x >= W/2.
  const atmosphere::Atmosphere a = earth();
  const int W = 16, Hh = 8;
  Table t = transmittance(a, W, Hh);
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) t.pixels[(std::size_t(y) * W + x) * 3 + c] = float(x);
  const runtime_cpp::CpuSampler s(a, t, std::nullopt);
  for (float h : {500.0f, 5000.0f, 40000.0f}) {
    const double R = a.bottom_radius_m;
    const float mu_h = float(-std::sqrt(h * (2 * R + h)) / (R + h));
    for (float eps : {1e-3f, 1e-5f}) {
      EXPECT_LE(s.optical_depth(h, mu_h + eps, false)[0], float(W / 2 - 1)) << h << " " << eps;
      EXPECT_GE(s.optical_depth(h, mu_h - eps, true)[0], float(W / 2)) << h << " " << eps;
    }
  }
}

// The cubic transmittance filter (docs/lut_format.md "Transmittance filtering") on tables of
// 32 x 12 texels (two view halves of 16), at texel-space positions s (texel i's centre at
// s = i).
Table transmittance_of(const atmosphere::Atmosphere& a, int size_mu, int size_r, double (*tau)(int x, int y, int c)) {
  Table t = transmittance(a, size_mu, size_r);
  for (int y = 0; y < size_r; ++y)
    for (int x = 0; x < size_mu; ++x)
      for (int c = 0; c < 3; ++c) t.pixels[(std::size_t(y) * size_mu + x) * 3 + c] = float(tau(x, y, c));
  return t;
}

// A cubic in each texel index (a tensor product plus cubics of either index alone, values
// 0.5-10 over the table), defined across the whole view axis.
double cubic_tau(double x, double y, int c) {
  const double u = x / 31.0, v = y / 11.0;
  const double p = 1.0 + 2.0 * u - 3.0 * u * u + 4.0 * u * u * u;
  const double q = 0.5 - v + 2.0 * v * v - 0.75 * v * v * v;
  return p * q + 3.0 * v * v * v - 2.0 * u * u * u + 1.0 + 0.25 * c;
}

TEST(CpuSampler, CubicTransmittanceReproducesCubics) {
  // Cubic Lagrange interpolation is exact for cubics, with centred and with one-sided
  // stencils, so anywhere in either half (edges and seam included) the filter returns the
  // polynomial up to float rounding: values <= 10, weights and position in float, measured max
  // deviation 2.2e-6; bound 1e-5. Bilinear is not exact (3.4e-3 off at the mid-table ray below).
  const atmosphere::Atmosphere a = earth();
  const Table t = transmittance_of(a, 32, 12, [](int x, int y, int c) { return cubic_tau(x, y, c); });
  const runtime_cpp::CpuSampler s(a, t, std::nullopt);
  double worst = 0.0;
  for (int half = 0; half < 2; ++half)
    for (int i = 0; i <= 150; ++i)
      for (int j = 0; j <= 110; ++j) {
        const float s_mu = float(16 * half) + 15.0f * float(i) / 150.0f, s_r = 11.0f * float(j) / 110.0f;
        const auto tau = s.cubic_optical_depth(s_mu, s_r, half == 1);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(tau[c] - cubic_tau(s_mu, s_r, c)));
      }
  EXPECT_LE(worst, 1e-5);
  // Through the sampler (mapping included): a sky ray mid-table, at its position from the
  // spec's mapping in double (docs/lut_format.md "The view axis").
  const float h = 20000.0f, mu = 0.3f;
  const double R = a.bottom_radius_m, H = a.thickness_m(), r = R + h;
  const double rho = std::sqrt(double(h) * (2 * R + h)), rho_top = std::sqrt(H * (2 * R + H));
  const double d = -r * mu + std::sqrt(r * r * mu * mu + (R + H) * (R + H) - r * r);
  const double x_lin = (d - (H - h)) / (rho + rho_top - (H - h));
  const double s_mu = (1.0 - std::sqrt(1.0 - x_lin)) * 15.0, s_r = rho / rho_top * 11.0;
  EXPECT_NEAR(s.optical_depth(h, mu, false)[0], cubic_tau(s_mu, s_r, 0), 1e-5);
  const runtime_cpp::CpuSampler bilinear(a, t, std::nullopt, runtime_cpp::Filtering::exact, runtime_cpp::TransmittanceFilter::bilinear);
  EXPECT_GT(std::abs(bilinear.optical_depth(h, mu, false)[0] - cubic_tau(s_mu, s_r, 0)), 1e-3);
}

TEST(CpuSampler, CubicTransmittanceNeverCrossesTheSeam) {
  // A jump of 100 at the seam between the halves, each half a cubic: the filter reproduces
  // each half's cubic up to its own edge only if no stencil reaches across (one texel of the
  // other half would move the result by ~100 x a weight of >= 0.06).
  const atmosphere::Atmosphere a = earth();
  auto jump = [](int x, int y, int c) { return cubic_tau(x, y, c) + (x >= 16 ? 100.0 : 0.0); };
  const runtime_cpp::CpuSampler s(a, transmittance_of(a, 32, 12, jump), std::nullopt);
  double worst = 0.0;
  for (int half = 0; half < 2; ++half)
    for (float d : {0.0f, 0.01f, 0.3f, 0.5f, 0.99f, 1.0f, 1.5f, 2.0f, 2.7f})
      for (float s_r : {0.0f, 0.4f, 5.5f, 11.0f}) {
        // Both ends of each half: the seam side (s = 15 - d sky, 16 + d ground) and the far edge.
        for (float s_mu : {half ? 16.0f + d : 15.0f - d, half ? 31.0f - d : d}) {
          const auto tau = s.cubic_optical_depth(s_mu, s_r, half == 1);
          worst = std::max(worst, std::abs(tau[1] - (cubic_tau(s_mu, s_r, 1) + (half ? 100.0 : 0.0))));
        }
      }
  EXPECT_LE(worst, 1e-4);  // values up to ~110 in float: measured max deviation 1.6e-5
  // Positions beyond the ray's half are clamped to its edge texel, not read in the other half.
  EXPECT_NEAR(s.cubic_optical_depth(20.0f, 3.0f, false)[0], jump(15, 3, 0), 1e-5);
  EXPECT_NEAR(s.cubic_optical_depth(10.0f, 3.0f, true)[0], jump(16, 3, 0), 1e-5);
  // And through the sampler, rays just above and below the horizon.
  for (float h : {500.0f, 5000.0f, 40000.0f}) {
    const double R = a.bottom_radius_m;
    const float mu_h = float(-std::sqrt(h * (2 * R + h)) / (R + h));
    for (float eps : {1e-3f, 1e-5f}) {
      EXPECT_LT(s.optical_depth(h, mu_h + eps, false)[0], 50.0f) << h << " " << eps;
      EXPECT_GT(s.optical_depth(h, mu_h - eps, true)[0], 50.0f) << h << " " << eps;
    }
  }
}

TEST(CpuSampler, CubicTransmittanceEqualsTheTexelAtTexelCentres) {
  // At s = i one cubic weight is exactly 1 and the others exactly 0, whatever the stencil
  // (centred or one-sided): the texel itself, bit for bit, on an irregular table.
  const atmosphere::Atmosphere a = earth();
  auto noise = [](int x, int y, int c) {
    return 5.0 + 4.0 * std::sin(12.9898 * x + 78.233 * y + 3.7 * c) * std::cos(0.37 * x * y);
  };
  const Table t = transmittance_of(a, 32, 12, noise);
  const runtime_cpp::CpuSampler s(a, t, std::nullopt);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 32; ++x) {
      const auto tau = s.cubic_optical_depth(float(x), float(y), x >= 16);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(tau[c], t.at(x, y, c)) << x << "," << y << "," << c;
    }
}

// Scattering: ln texel = 1e-3 (x + 100 y) - 5 for both components, channels apart by 0.1.
Table scattering(const atmosphere::Atmosphere& a, int nr, int nmu, int nmus, int nnu) {
  Table t;
  t.meta = meta(a, TableKind::scattering);
  t.meta.size_r = nr;
  t.meta.size_mu = nmu;
  t.meta.size_mu_s = nmus;
  t.meta.size_nu = nnu;
  t.meta.mu_s_min = -0.5;
  for (int y = 0; y < nr * nmu; ++y)
    for (int x = 0; x < nnu * nmus; ++x)
      for (int k = 0; k < 6; ++k) t.pixels.push_back(1e-3f * float(x + 100 * y) - 5.0f + 0.1f * float(k % 3));
  return t;
}

TEST(CpuSampler, ScatteringTexelCentresReturnTheirTexel) {
  const atmosphere::Atmosphere a = earth();
  const int nr = 4, nmu = 16, nmus = 8, nnu = 4;
  const runtime_cpp::CpuSampler s(a, std::nullopt, scattering(a, nr, nmu, nmus, nnu));
  const auto rows = lut_formats::view_texels(a, nr, nmu);
  const auto mus = lut_formats::scattering_mu_s(a, nr, nmus);  // per altitude slice (mapping version 2)
  for (int i_r = 0; i_r < nr; ++i_r)
    for (int i_mu = 0; i_mu < nmu; ++i_mu)
      for (int i_mus = 0; i_mus < nmus; ++i_mus)
        for (int i_nu = 0; i_nu < nnu; ++i_nu) {
          const auto& row = rows[i_r * nmu + i_mu];
          if (row.length_m <= 0.0) continue;  // decoded value times d = 0
          const double mu_s = mus[i_r * nmus + i_mus];
          const double nu = lut_formats::scattering_nu(i_nu, nnu, row.mu, mu_s);
          std::array<float, 3> ray{}, mie{};
          s.scattering(float(row.altitude_m), float(row.mu), float(mu_s), float(nu),
                       row.hits_ground, ray, mie);
          const double d_over_h = row.length_m / a.thickness_m();
          const double got = std::log(ray[0] / d_over_h);
          // View or sun at the zenith or nadir (s = 0 in float): nu cannot depend on the
          // azimuth, every slice holds the same geometry and the lookup reads the last one.
          const float muf = float(row.mu), musf = float(mu_s);
          const bool no_azimuth = (1 - muf * muf) * (1 - musf * musf) == 0.0f;
          const int x = (no_azimuth ? nnu - 1 : i_nu) * nmus + i_mus, y = i_r * nmu + i_mu;
          // float32 coordinates land near the centre (value slope 1e-3 per texel in x, 0.1 in
          // y): measured max deviation 8.7e-5; bound 1e-3.
          EXPECT_NEAR(got, 1e-3 * (x + 100 * y) - 5.0, 1e-3) << i_r << " " << i_mu << " " << i_mus << " " << i_nu;
          EXPECT_NEAR(std::log(ray[2] / ray[0]), 0.2, 1e-5);
          EXPECT_NEAR(std::log(mie[1] / ray[1]), 0.0, 1e-6);
        }
}

// The texels' rays on the ground itself (h = 0): every ground ray has length 0, and each
// texel but the nadir's takes the limit of its ray as h -> 0, a direction just below the
// horizontal that still meets the ground (the view axis's inverse, skylut_mu_ground_from_x, as
// lut_formats::view_texels uses it). The limit is checked
// against the texel's own direction a millimetre up: the mapping's
// mu ~ -(1 + (1 - x)^2) / (1 - x) sqrt(h / 2R) is at most 3.5e-4 from it there (x <= 38/39);
// bound 1e-3.
TEST(TexelGeometry, GroundTexelsOnTheGroundTakeTheirRaysLimit) {
  const atmosphere::Atmosphere a = earth();
  const int nr = 8, nmu = 80, half = nmu / 2;
  const auto rows = lut_formats::view_texels(a, nr, nmu);
  const auto up = lut_formats::view_texels(a, nr, nmu, 1e-3);  // the altitude axis from 1 mm
  ASSERT_EQ(rows[0].altitude_m, 0.0);
  for (int i = half; i < nmu; ++i) {
    const auto& t = rows[std::size_t(i)];
    ASSERT_TRUE(t.hits_ground);
    EXPECT_EQ(t.length_m, 0.0) << i;
    EXPECT_TRUE(shared_math::f64::skylut_ray_hits_ground(a.bottom_radius_m, 0.0, t.mu)) << i;
    if (i == nmu - 1) {
      EXPECT_EQ(t.mu, -1.0);  // the nadir
    } else {
      EXPECT_LT(t.mu, 0.0) << i;
      EXPECT_NEAR(t.mu, up[std::size_t(i)].mu, 1e-3) << i;
    }
  }
}

// view_ray_scattering: a lit camera gets scattering() unchanged; a camera in the planet's
// shadow gets scattering() at the shadow exit x times exp(-(tau(camera) - tau(x))) from the
// transmittance table (docs/lut_format.md, "A sampler, step by step"); a ray wholly in the
// shadow gets zero.
TEST(CpuSampler, ViewRayScatteringStartsAtTheShadowExit) {
  const atmosphere::Atmosphere a = earth();
  // Optical depth falling with altitude, as real ones do (the synthetic one above grows):
  // tau = 1e-3 x + 0.1 (size_r - 1 - y), so T(camera, x) < 1 for a point x above the camera.
  Table t = transmittance(a, 16, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) t.pixels[(y * 16 + x) * 3 + c] = 1e-3f * float(x) + 0.1f * float(7 - y);
  const runtime_cpp::CpuSampler s(a, t, scattering(a, 4, 16, 8, 4));
  auto run = [&](double h, double mu, double mu_s, double nu, bool view_ray) {
    std::array<float, 3> ray{}, mie{};
    if (view_ray)  // the tables' own path (view_ray_scattering marches where they are weak)
      s.table_view_ray_scattering(float(h), float(mu), float(mu_s), float(nu), false, ray, mie);
    else
      s.scattering(float(h), float(mu), float(mu_s), float(nu), false, ray, mie);
    return std::pair{ray, mie};
  };
  // Lit camera (sun at the zenith): identical to scattering().
  EXPECT_EQ(run(5000.0, 0.3, 1.0, 0.3, true), run(5000.0, 0.3, 1.0, 0.3, false));
  // Camera on the night side (sun 30 deg below) looking at the zenith, away from the sun:
  // all of the ray is in the shadow.
  const auto dark = run(5000.0, 1.0, -0.5, -0.5, true);
  EXPECT_EQ(dark.first, (std::array<float, 3>{}));
  EXPECT_EQ(dark.second, (std::array<float, 3>{}));
  // Camera at 30 km in the shadow (sun 6.9 deg below its horizon plane, its geometric
  // horizon dips 5.6 deg) looking up towards the sun's azimuth: the ray leaves the shadow.
  // The exit found here independently, by bisection on the shadow's definition (behind the
  // planet and within R of the axis) in a plane with z the camera's zenith.
  const double R = a.bottom_radius_m, h = 30000.0, mu = 0.2, mu_s = -0.12;
  const double nu = mu * mu_s + std::sqrt((1 - mu * mu) * (1 - mu_s * mu_s));  // same azimuth
  const double vx = std::sqrt(1 - mu * mu), sx = std::sqrt(1 - mu_s * mu_s);
  auto shadowed = [&](double t_m) {
    const double x = t_m * vx, z = R + h + t_m * mu, along = x * sx + z * mu_s;
    return along < 0 && x * x + z * z - along * along < R * R;
  };
  ASSERT_TRUE(shadowed(0.0));
  double lo = 0.0, hi = 1e6;
  ASSERT_FALSE(shadowed(hi));
  for (int i = 0; i < 100; ++i) (shadowed(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  const double x = hi * vx, z = R + h + hi * mu, r_x = std::hypot(x, z);
  const double h_x = r_x - R, mu_x = (x * vx + z * mu) / r_x, mu_s_x = (x * sx + z * mu_s) / r_x;
  const auto at_x = run(h_x, mu_x, mu_s_x, nu, false);
  const auto got = run(h, mu, mu_s, nu, true);
  const auto tau = s.optical_depth(float(h), float(mu), false);
  const auto tau_x = s.optical_depth(float(h_x), float(mu_x), false);
  for (int c = 0; c < 3; ++c) {
    ASSERT_GT(tau[c], tau_x[c]);
    const double t_x = std::exp(-(double(tau[c]) - double(tau_x[c])));
    ASSERT_GT(at_x.first[c], 0.0f);
    // The sampler finds x in float: ~1e-7 relative in its position and cosines, times the
    // synthetic tables' slopes (<= 1e-3 per texel, texels ~1e-2 wide in the coordinates)
    // stays far below 1e-4; bound 1e-4.
    EXPECT_NEAR(got.first[c] / (t_x * at_x.first[c]), 1.0, 1e-4) << c;
    EXPECT_NEAR(got.second[c] / (t_x * at_x.second[c]), 1.0, 1e-4) << c;
  }
}

// The multiple component (docs/lut_format.md "Multiple scattering"): its channels decode like
// the others (texel = ln(M H / d)) on its own sun axis, uniform in mu_s (forward and inverse:
// at its texel centres the lookup returns the texel), sample() adds E M without a phase
// function, and a camera in the planet's shadow looks it up where it is, while its single
// scattering starts at the shadow's exit.
TEST(CpuSampler, MultipleScatteringIsLookedUpAtTheCameraWithoutAPhase) {
  const atmosphere::Atmosphere a = earth();
  const int nr = 4, nmu = 16, nmus = 8, nnu = 4;
  Table sc = scattering(a, nr, nmu, nmus, nnu);
  // Nine channels: the six above and the multiple component, ln values 1 above Rayleigh's.
  Table all = sc;
  all.meta.multiple = true;
  all.meta.multiple_scattering = "approx";
  all.pixels.clear();
  for (std::size_t i = 0; i < sc.pixels.size() / 6; ++i) {
    for (int k = 0; k < 6; ++k) all.pixels.push_back(sc.pixels[i * 6 + k]);
    for (int k = 0; k < 3; ++k) all.pixels.push_back(sc.pixels[i * 6 + k] + 1.0f);
  }
  Table t = transmittance(a, 16, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) t.pixels[(y * 16 + x) * 3 + c] = 1e-3f * float(x) + 0.1f * float(7 - y);
  const runtime_cpp::CpuSampler with(a, t, all), without(a, t, sc);
  const auto range = all.meta.multiple_mu_s_range();
  EXPECT_DOUBLE_EQ(range.hi, 1.0);
  EXPECT_NEAR(range.lo, std::cos(110.0 * std::numbers::pi / 180.0), 1e-15);
  // The multiple component's own view and sun axes: its texel centres return their texel only
  // when the sampler maps the view on the multiple component's view axis (both halves).
  const auto rows = lut_formats::view_texels(a, nr, nmu, 0.0, -1.0, lut_formats::ViewAxis::multiple);
  const auto mus = lut_formats::multiple_scattering_mu_s(nr, nmus, range);
  for (int i_r = 0; i_r < nr; ++i_r)
    for (int i_mu = 0; i_mu < nmu; ++i_mu)
      for (int i_mus = 0; i_mus < nmus; ++i_mus)
        for (int i_nu = 0; i_nu < nnu; ++i_nu) {
          const auto& row = rows[i_r * nmu + i_mu];
          if (row.length_m <= 0.0) continue;
          const double mu_s = mus[i_r * nmus + i_mus];
          const double nu = lut_formats::scattering_nu(i_nu, nnu, row.mu, mu_s);
          const auto m = with.multiple_scattering(float(row.altitude_m), float(row.mu), float(mu_s), float(nu), row.hits_ground);
          const float muf = float(row.mu), musf = float(mu_s);
          const bool no_azimuth = (1 - muf * muf) * (1 - musf * musf) == 0.0f;
          const int x = (no_azimuth ? nnu - 1 : i_nu) * nmus + i_mus, y = i_r * nmu + i_mu;
          // As ScatteringTexelCentresReturnTheirTexel: measured max deviation below 1e-4; bound 1e-3.
          EXPECT_NEAR(std::log(m[0] / (row.length_m / a.thickness_m())), 1e-3 * (x + 100 * y) - 4.0, 1e-3)
              << i_r << " " << i_mu << " " << i_mus << " " << i_nu;
          EXPECT_EQ(without.multiple_scattering(float(row.altitude_m), float(row.mu), float(mu_s), float(nu),
                                                row.hits_ground),
                    (std::array<float, 3>{}));
        }
  // The shadowed camera of ViewRayScatteringStartsAtTheShadowExit: sun 6.9 deg below, 30 km.
  const double vz = std::acos(0.2) * 180.0 / std::numbers::pi, sz = std::acos(-0.12) * 180.0 / std::numbers::pi;
  const runtime_cpp::SampledSky got = with.sample(30000.0, vz, sz, 0.0), single = without.sample(30000.0, vz, sz, 0.0);
  const float mu = float(std::cos(vz * std::numbers::pi / 180.0)), mu_s = float(std::cos(sz * std::numbers::pi / 180.0));
  const float nu = float(std::cos((vz - sz) * std::numbers::pi / 180.0));
  const auto m = with.multiple_scattering(30000.0f, mu, mu_s, nu, false);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(got.rayleigh[c], single.rayleigh[c]);  // single scattering is unchanged
    EXPECT_EQ(got.mie[c], single.mie[c]);
    ASSERT_GT(m[c], 0.0f);
    EXPECT_NEAR(got.multiple[c] / (a.solar_irradiance[c] * m[c]), 1.0, 1e-6) << c;  // at the camera, no phase
    EXPECT_NEAR(got.radiance[c], got.rayleigh[c] + got.mie[c] + got.multiple[c], 1e-6 * got.radiance[c]);
    EXPECT_EQ(single.multiple[c], 0.0);
  }
}

TEST(CpuSampler, EightBitWeightsStayWithinHalfAStep) {
  // Hardware filtering rounds each weight to 1/256, moving the result along each filtered axis
  // by at most half a step (1/512) of the difference between neighbours. In log units of this
  // table that difference is 1e-3 along u (sun zenith), 0.1 along v (one view row) and 1.6
  // along w (one altitude slice = 16 rows); the view-sun lerp is computed in the shader and
  // not quantized. Bound: (1e-3 + 0.1 + 1.6) / 512.
  const atmosphere::Atmosphere a = earth();
  const int nr = 4, nmu = 16, nmus = 8, nnu = 4;
  const auto table = scattering(a, nr, nmu, nmus, nnu);
  const runtime_cpp::CpuSampler exact(a, std::nullopt, table, runtime_cpp::Filtering::exact);
  const runtime_cpp::CpuSampler gpu(a, std::nullopt, table, runtime_cpp::Filtering::gpu_8bit_weights);
  double worst = 0.0;
  for (float h : {300.0f, 7000.0f, 60000.0f})
    for (float mu : {-0.7f, -0.1f, 0.05f, 0.6f})
      for (float mu_s : {-0.3f, 0.1f, 0.8f}) {
        const double R = a.bottom_radius_m;
        const bool ground = mu < 0 && (R + h) * (R + h) * mu * mu - h * (2 * R + h) > 0;
        std::array<float, 3> r1{}, m1{}, r2{}, m2{};
        exact.scattering(h, mu, mu_s, 0.123f, ground, r1, m1);
        gpu.scattering(h, mu, mu_s, 0.123f, ground, r2, m2);
        worst = std::max(worst, double(std::abs(std::log(r2[0] / r1[0]))));
      }
  EXPECT_LE(worst, (1e-3 + 0.1 + 1.6) / 512.0 + 1e-6);
  EXPECT_GT(worst, 0.0);  // the modes do differ
}

}  // namespace
