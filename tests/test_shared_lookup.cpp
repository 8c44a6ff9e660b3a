// The table-lookup arithmetic of the shared math (shared_math/skylut_math/lookup.glsl,
// camera_entry.glsl and the ray helpers they use), as compiled for C++ in double and float:
// each function against a closed form or an independent formula (the OpenGL spec's texel
// selection, Lagrange interpolation, vector geometry), and forward/inverse pairs.
#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "skylut/lut_formats/lut_file.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
namespace d = skylut::shared_math::f64;
namespace f = skylut::shared_math::f32;

constexpr double kR = 6360e3, kH = 100e3;  // Earth preset radii (m)

// --- Clamp-to-edge linear addressing ---------------------------------------------------------

// GL_LINEAR + GL_CLAMP_TO_EDGE as the OpenGL 4.6 core spec (section 8.14.2) writes it: texels
// i0 = floor(u' - 1/2), i1 = i0 + 1 with u' = n u, each clamped to [0, n - 1] on its own, and
// alpha = frac(u' - 1/2).
double gl_spec_linear(const std::vector<double>& texels, double u) {
  const int n = static_cast<int>(texels.size());
  const double x = n * u - 0.5;
  const double fl = std::floor(x);
  const double alpha = x - fl;
  const int i0 = std::clamp(static_cast<int>(fl), 0, n - 1), i1 = std::clamp(static_cast<int>(fl) + 1, 0, n - 1);
  return (1.0 - alpha) * texels[i0] + alpha * texels[i1];
}

TEST(SharedLookup, TexelAddressingEqualsTheGlSpec) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  for (int n : {1, 2, 3, 8, 64}) {
    std::vector<double> texels(n);
    for (double& t : texels) t = value(rng);
    for (int k = -200; k <= 1200; ++k) {
      const double u = k / 1000.0;  // beyond both edges too
      const double i0 = d::skylut_texel_index(u, n), frac = d::skylut_texel_fraction(u, n);
      ASSERT_EQ(i0, std::floor(i0)) << n << " " << u;
      ASSERT_GE(i0, 0.0);
      ASSERT_LE(i0, std::max(n - 2, 0));
      ASSERT_GE(frac, 0.0);
      ASSERT_LE(frac, 1.0);
      const int i = static_cast<int>(i0);
      const double ours = (1.0 - frac) * texels[i] + frac * texels[std::min(i + 1, n - 1)];
      // The two forms round n u - 1/2 and the weight differently: a few double ulps of
      // quantities up to n = 64 (64 * 2.2e-16 = 1.4e-14); bound 1e-13 on values in [0, 1].
      EXPECT_NEAR(ours, gl_spec_linear(texels, u), 1e-13) << "n=" << n << " u=" << u;
    }
  }
}

TEST(SharedLookup, TexelAddressingOnTexelCentres) {
  // At texel centre i (u = (i + 1/2) / n) the whole weight is on texel i (exact in binary for
  // these power-of-two n).
  for (int n : {2, 4, 16}) {
    for (int i = 0; i < n; ++i) {
      const double u = (i + 0.5) / n;
      const double i0 = d::skylut_texel_index(u, n), frac = d::skylut_texel_fraction(u, n);
      EXPECT_EQ(i0 + frac, double(i)) << n << " " << i;
      EXPECT_TRUE(frac == 0.0 || (i == n - 1 && frac == 1.0)) << n << " " << i;
    }
  }
  // An axis of one texel: always that texel.
  for (double u : {-1.0, 0.0, 0.5, 1.0, 2.0}) {
    EXPECT_EQ(f::skylut_texel_index(float(u), 1.0f), 0.0f);
    EXPECT_EQ(f::skylut_texel_fraction(float(u), 1.0f), 0.0f);
  }
}

// --- Cubic stencil --------------------------------------------------------------------------

TEST(SharedLookup, CubicWeightsAreLagrangeBasis) {
  // At the nodes: exactly 1 on the node's texel, exactly 0 elsewhere (float and double).
  for (int j = 0; j < 4; ++j)
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(d::skylut_cubic_weight(double(j), k), j == k ? 1.0 : 0.0) << j << " " << k;
      EXPECT_EQ(f::skylut_cubic_weight(float(j), k), j == k ? 1.0f : 0.0f) << j << " " << k;
    }
  const std::array<double, 4> cubic{0.7, -1.3, 0.45, 0.11};  // p(x) = sum c_i x^i
  auto p = [&](double x) { return cubic[0] + x * (cubic[1] + x * (cubic[2] + x * cubic[3])); };
  for (int i = 0; i <= 300; ++i) {
    const double t = i / 100.0;
    double sum = 0.0, interpolated = 0.0;
    for (int k = 0; k < 4; ++k) {
      sum += d::skylut_cubic_weight(t, k);
      interpolated += d::skylut_cubic_weight(t, k) * p(k);
    }
    // Weights of magnitude <= 1 for t in [0, 3], each a few roundings: 1e-14 on the sum.
    EXPECT_NEAR(sum, 1.0, 1e-14) << t;
    // Cubics are reproduced exactly up to rounding: |p(k)| <= 2 here, so 1e-13.
    EXPECT_NEAR(interpolated, p(t), 1e-13) << t;
    // Float: the same to float rounding (weights computed in 4 float operations, 1e-6).
    float sum_f = 0.0f;
    for (int k = 0; k < 4; ++k) sum_f += f::skylut_cubic_weight(float(t), k);
    EXPECT_NEAR(sum_f, 1.0f, 1e-6f) << t;
  }
}

TEST(SharedLookup, StencilStaysInsideItsTexels) {
  for (int m = 4; m <= 10; ++m)
    for (double lo : {0.0, 5.0}) {
      for (int i = -40; i <= 10 * (m + 4); ++i) {
        const double s = lo - 2.0 + i / 10.0;
        const double start = d::skylut_stencil_start(s, lo, m);
        ASSERT_EQ(start, std::floor(start));
        ASSERT_GE(start, lo) << m << " " << s;
        ASSERT_LE(start + 3.0, lo + m - 1.0) << m << " " << s;  // last texel inside
        // Centred wherever the centred stencil fits.
        if (s >= lo + 1.0 && s < lo + m - 2.0) {
          EXPECT_EQ(start, std::floor(s) - 1.0) << m << " " << s;
        }
        // A position inside the texels is inside the stencil: offset t in [0, 3].
        if (s >= lo && s <= lo + m - 1.0) {
          EXPECT_GE(s - start, 0.0);
          EXPECT_LE(s - start, 3.0);
        }
      }
    }
}

TEST(SharedLookup, StencilPositionIsTheTexelCentreMapping) {
  // x = 0 and 1 land on the first and last texel exactly; in between, the texel-space position
  // of the texel-centred coordinate tc(x) (skylut_tc_from_unit), minus lo.
  for (int m : {4, 16, 64}) {
    EXPECT_EQ(d::skylut_stencil_position(0.0, 8.0, m), 8.0);
    EXPECT_EQ(d::skylut_stencil_position(1.0, 8.0, m), 8.0 + m - 1.0);
    EXPECT_EQ(d::skylut_stencil_position(-0.5, 0.0, m), 0.0);  // clamped
    EXPECT_EQ(d::skylut_stencil_position(1.5, 0.0, m), m - 1.0);
    for (int i = 0; i <= 100; ++i) {
      const double x = i / 100.0;
      // n u - 1/2 with u = 1/(2n) + x (1 - 1/n): a few double ulps of m (bound 1e-12).
      EXPECT_NEAR(d::skylut_stencil_position(x, 0.0, m),
                  d::skylut_texel_position(d::skylut_tc_from_unit(x, m), m), 1e-12)
          << m << " " << x;
    }
  }
}

// --- Scattering table ------------------------------------------------------------------------

TEST(SharedLookup, NuSlicePairReconstructsTheCoordinate) {
  for (int n : {2, 3, 8, 13}) {
    for (int k = 0; k < n; ++k) {  // slice k holds x = k / (n - 1)
      const double x = double(k) / (n - 1);
      const double slice = d::skylut_nu_slice(x, n), frac = d::skylut_nu_fraction(x, n);
      if (k < n - 1) {
        EXPECT_EQ(slice, double(k)) << n << " " << k;
        EXPECT_NEAR(frac, 0.0, 1e-15) << n << " " << k;  // x (n - 1) rounds to k within an ulp
      } else {
        EXPECT_EQ(slice, n - 2.0);  // the last slice is the upper one of the last pair
        EXPECT_EQ(frac, 1.0);
      }
    }
    for (int i = 0; i <= 1000; ++i) {
      const double x = i / 1000.0;
      const double slice = d::skylut_nu_slice(x, n), frac = d::skylut_nu_fraction(x, n);
      ASSERT_EQ(slice, std::floor(slice));
      ASSERT_GE(slice, 0.0);
      ASSERT_LE(slice, n - 2.0);
      ASSERT_GE(frac, 0.0);
      ASSERT_LE(frac, 1.0);
      EXPECT_NEAR(slice + frac, x * (n - 1), 1e-13) << n << " " << x;
    }
  }
}

TEST(SharedLookup, ScatteringUStaysInItsSlice) {
  // Slice k's texels are k m .. k m + m - 1 of the n m wide table: the packed coordinate of a
  // sun coordinate u_s lands at texel-space position k m + (that of u_s on an axis of m), but
  // for the margin that keeps it off the slice's edges: 4 n m 2^-24 texels (+ a few double ulps).
  const int n = 8, m = 16;
  const double margin = 4.0 * n * m * std::ldexp(1.0, -24);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i <= 50; ++i) {
      const double u_s = d::skylut_tc_from_unit(i / 50.0, m);
      const double x = d::skylut_texel_position(d::skylut_scattering_u(k, u_s, n, m), n * m);
      EXPECT_NEAR(x, k * m + d::skylut_texel_position(u_s, m), margin + 1e-12) << k << " " << u_s;
      EXPECT_GE(x, k * m + margin - 1e-12) << k << " " << u_s;
      EXPECT_LE(x, k * m + m - 1 - margin + 1e-12) << k << " " << u_s;
    }
  // One texel per block (a fixed sun): its centre.
  EXPECT_DOUBLE_EQ(d::skylut_scattering_u(3, 0.5, n, 1), 3.5 / n);
}

// In float, as a sampler computes it: the sun axis's ends (u_s at the first and last texel
// centres) stay inside their slice after the sampler's own u W - 0.5, for every slice of the
// default table's 10 x 40 layout and others. Without the margin the default's slice 7 at the
// zenith end landed at 319.0000172, mixing 1.7e-5 of slice 8's horizon texel into the sun at
// the zenith (docs/lut_format.md "Axes").
TEST(SharedLookup, ScatteringUInFloatNeverReachesTheNextSlice) {
  for (const auto& [n, m] : {std::pair{10, 40}, std::pair{13, 40}, std::pair{8, 64}, std::pair{64, 1024 / 64},
                             std::pair{25, 57}}) {
    const float width = float(n * m);
    for (int k = 0; k < n; ++k)
      for (const float x_s : {0.0f, 1.0f}) {
        const float u = f::skylut_scattering_u(float(k), f::skylut_tc_from_unit(x_s, float(m)), float(n), float(m));
        const float pos = u * width - 0.5f;  // texel space, as a bilinear filter computes it
        EXPECT_GE(pos, float(k * m)) << n << "x" << m << " slice " << k << " end " << x_s;
        EXPECT_LE(pos, float(k * m + m - 1)) << n << "x" << m << " slice " << k << " end " << x_s;
      }
  }
}

TEST(SharedLookup, DecodeZeroThreshold) {
  static_assert(d::kScatteringZero == skylut::lut_formats::kScatteringZero);
  const double zero = d::kScatteringZero;
  EXPECT_EQ(d::skylut_decode_scattering(0.0), 1.0);
  EXPECT_DOUBLE_EQ(d::skylut_decode_scattering(std::log(2.5e-3)), 2.5e-3);
  EXPECT_GT(d::skylut_decode_scattering(std::log(zero * 1.01)), 0.0);
  EXPECT_EQ(d::skylut_decode_scattering(std::log(zero * 0.99)), 0.0);
  // The format's floor (a fully shadowed texel) decodes to an exact zero, also when filtered
  // half-way with a texel at the threshold: sqrt(1e-30 * 1e-25) < 1e-25.
  EXPECT_EQ(d::skylut_decode_scattering(std::log(skylut::lut_formats::kScatteringFloor)), 0.0);
  EXPECT_EQ(f::skylut_decode_scattering(0.5f * (std::log(float(skylut::lut_formats::kScatteringFloor)) +
                                                std::log(float(zero)))),
            0.0f);
}

TEST(SharedLookup, RayLengthOverThickness) {
  EXPECT_EQ(d::skylut_ray_length_over_thickness(kR, kH, 0.0, 1.0, false), 1.0);  // zenith, ground
  EXPECT_NEAR(d::skylut_ray_length_over_thickness(kR, kH, 2000.0, -1.0, true), 2000.0 / kH, 1e-15);
  for (double mu : {-0.3, -0.05, 0.0, 0.2}) {
    const double h = 1500.0;
    const bool ground = d::skylut_ray_hits_ground(kR, h, mu);
    const double end = ground ? d::skylut_distance_to_ground(kR, h, mu) : d::skylut_distance_to_top(kR, kH, h, mu);
    EXPECT_EQ(d::skylut_distance_to_end(kR, kH, h, mu, ground), end) << mu;
    EXPECT_EQ(d::skylut_ray_length_over_thickness(kR, kH, h, mu, ground), end / kH) << mu;
  }
}

// --- Ray helpers and camera entry --------------------------------------------------------------

TEST(SharedLookup, PerigeeIsTheClosestApproach) {
  for (double h : {0.0, 1000.0, 80e3})
    for (double mu : {-0.9, -0.2, -0.01}) {
      const double r = kR + h;
      const double t_p = d::skylut_perigee_distance(r, mu);
      EXPECT_EQ(t_p, -r * mu);
      // r(t_p) = r sqrt(1 - mu^2) (the right triangle centre-origin-perigee); double rounding
      // of r^2 ~ 4e13 m^2 then a square root: 1e-9 relative.
      const double r_p = d::skylut_radius_along_ray(kR, h, mu, t_p);
      EXPECT_NEAR(r_p, r * std::sqrt(1.0 - mu * mu), 1e-9 * r) << h << " " << mu;
      EXPECT_LT(r_p, d::skylut_radius_along_ray(kR, h, mu, 0.99 * t_p));
      EXPECT_LT(r_p, d::skylut_radius_along_ray(kR, h, mu, 1.01 * t_p));
      // The ray is horizontal there: its own zenith cosine is 0 (r mu + t_p = 0 exactly).
      EXPECT_EQ(d::skylut_zenith_cosine_at_distance(kR, h, mu, mu, 1.0, t_p), 0.0);
    }
}

TEST(SharedLookup, EntryInsideKeepsTheCamera) {
  for (double h : {-50.0, 0.0, 5000.0, kH}) {
    EXPECT_EQ(d::skylut_entry_distance(kR, kH, h, -0.3), 0.0) << h;
    EXPECT_EQ(d::skylut_entry_mu(kR, h, -0.3, d::skylut_entry_distance(kR, kH, h, -0.3)), -0.3) << h;
    EXPECT_EQ(d::skylut_entry_mu_s(kR, h, -0.3, 0.4, 0.1, d::skylut_entry_distance(kR, kH, h, -0.3)), 0.4) << h;
    EXPECT_EQ(d::skylut_entry_altitude(kH, h), std::max(h, 0.0)) << h;
  }
  EXPECT_EQ(d::skylut_entry_altitude(kH, 3 * kH), kH);
}

TEST(SharedLookup, EntryFromSpaceMatchesVectorGeometry) {
  using V = std::array<double, 3>;
  auto dot = [](const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  const double top = kR + kH;
  int entries = 0;
  for (double h : {150e3, 400e3, 36000e3})
    for (double view_zenith_deg : {180.0, 170.0, 160.0, 135.0, 100.0}) {
      const double r = kR + h;
      const double mu = std::cos(view_zenith_deg * M_PI / 180.0);
      const double b = r * mu, c = r * r - top * top;
      const double disc = b * b - c;
      const double t_in = d::skylut_entry_distance(kR, kH, h, mu);
      if (b >= 0.0 || disc <= 0.0) {
        EXPECT_EQ(t_in, -1.0) << h << " " << view_zenith_deg;  // misses the top sphere
        continue;
      }
      // The near root of |X0 + t v| = R + H by the textbook formula (fine in double here).
      const double t_closed = -b - std::sqrt(disc);
      EXPECT_NEAR(t_in, t_closed, 1e-9 * t_closed) << h << " " << view_zenith_deg;
      // The entry point in 3D: camera X0 = r z, view v in the x-z plane, a sun off that plane.
      const double s_v = std::sqrt(1.0 - mu * mu);
      const V v{s_v, 0.0, mu};
      const double sun_zenith = 1.2, sun_azimuth = 0.7;
      const V sun{std::sin(sun_zenith) * std::cos(sun_azimuth), std::sin(sun_zenith) * std::sin(sun_azimuth),
                  std::cos(sun_zenith)};
      const V x{t_in * v[0], t_in * v[1], r + t_in * v[2]};
      const double r_x = std::sqrt(dot(x, x));
      EXPECT_NEAR(r_x, top, 1e-6) << h << " " << view_zenith_deg;  // on the top sphere, 1 um
      const double nu = dot(v, sun);
      // Cosines of O(1) from coordinates of O(1e7) m: 1e-12 covers double rounding.
      EXPECT_NEAR(d::skylut_entry_mu(kR, h, mu, t_in), dot(x, v) / r_x, 1e-12) << h << " " << view_zenith_deg;
      EXPECT_NEAR(d::skylut_entry_mu_s(kR, h, mu, sun[2], nu, t_in), dot(x, sun) / r_x, 1e-12)
          << h << " " << view_zenith_deg;
      EXPECT_EQ(d::skylut_entry_altitude(kH, h), kH);
      ++entries;
    }
  EXPECT_GE(entries, 8);  // most of the 15 cases enter (the others check the miss)
  // Straight down from 400 km: the entry is 300 km below, the cosines do not change.
  EXPECT_NEAR(d::skylut_entry_distance(kR, kH, 400e3, -1.0), 300e3, 1e-9 * 300e3);
  const double down_m = d::skylut_entry_distance(kR, kH, 400e3, -1.0);
  EXPECT_NEAR(d::skylut_entry_mu(kR, 400e3, -1.0, down_m), -1.0, 1e-15);
  EXPECT_NEAR(d::skylut_entry_mu_s(kR, 400e3, -1.0, 0.3, -0.3, down_m), 0.3, 1e-15);
}

TEST(SharedLookup, Float32EntryMatchesDouble) {
  // The float path (what the runtime and the CPU sampler compute) against double at the same
  // float inputs: the entry distance is a quadratic's stable root of O(1e6 m) terms, measured
  // within 2.5e-7 relative of double; bound 1e-5 (40x). Cosines measured within 8e-8; bound 1e-5.
  for (double h : {150e3, 400e3, 2000e3})
    for (double mu : {-1.0, -0.9, -0.6, -0.3}) {
      const float hf = float(h), mf = float(mu);
      const double t_d = d::skylut_entry_distance(kR, kH, hf, mf);
      if (t_d < 0.0) continue;
      const float t_f = f::skylut_entry_distance(float(kR), float(kH), hf, mf);
      EXPECT_NEAR(t_f, t_d, 1e-5 * t_d) << h << " " << mu;
      EXPECT_NEAR(f::skylut_entry_mu(float(kR), hf, mf, t_f), d::skylut_entry_mu(kR, hf, mf, t_d), 1e-5)
          << h << " " << mu;
      EXPECT_NEAR(f::skylut_entry_mu_s(float(kR), hf, mf, 0.5f, 0.1f, t_f),
                  d::skylut_entry_mu_s(kR, hf, mf, 0.5f, 0.1f, t_d), 1e-5)
          << h << " " << mu;
    }
}

}  // namespace
