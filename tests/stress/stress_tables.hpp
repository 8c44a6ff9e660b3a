// Table helpers shared by the stress tests of the CPU sampler and of the GLSL runtime: the view
// ray as the samplers see it (float32), the optical depth along it as aerial perspective
// computes it, and the table's own interpolation error at a lookup (docs/testing.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut_math/shared_math.hpp"
#include "stress_cases.hpp"

namespace skylut::stress {

// Where a sampler's view ray starts in the shell and how long it is there, with the samplers'
// own float steps (CpuSampler::sample, skylut_sky.glsl): clamped to the ground, or moved to the
// entry point when above the top.
struct FloatRay {
  bool enters = true;
  float h = 0, mu = 0;
  bool ground = false;
  float length = 0;
};
inline FloatRay float_ray(const atmosphere::Atmosphere& a, double altitude_m, double view_zenith_deg) {
  namespace f = shared_math::f32;
  const float R = float(a.bottom_radius_m), H = float(a.thickness_m());
  FloatRay out;
  float h = std::max(float(altitude_m), 0.0f);
  float mu = float(std::cos(radians(view_zenith_deg)));
  if (h > H) {
    const float t_in = f::skylut_distance_to_top_from_outside(R, H, h, mu);
    if (t_in < 0) {
      out.enters = false;
      return out;
    }
    const float r_in = f::skylut_radius_along_ray(R, h, mu, t_in);
    mu = f::skylut_zenith_cosine_along_ray(R + h, mu, 1.0f, t_in, r_in);
    h = H;
  }
  out.h = h;
  out.mu = mu;
  out.ground = f::skylut_ray_hits_ground(R, h, mu);
  out.length = out.ground ? f::skylut_distance_to_ground(R, h, mu) : f::skylut_distance_to_top(R, H, h, mu);
  return out;
}

// The table's own interpolation error at the lookup of (h, mu) in the ray's half: for linear
// interpolation along an axis of spacing s the error is s^2 |f''| t (1 - t) / 2 <= s^2 |f''| / 8,
// and s^2 f'' is the second difference of the texels. So per channel (max over the four texels
// of the cell of |second difference| along mu (inside the half) + along r) / 8. The sampler may
// filter with a cubic stencil instead, whose error on the same data is smaller where the data
// are smooth; callers take twice this as their slack.
inline std::array<double, 3> interpolation_error(const lut_formats::Table& t, const atmosphere::Atmosphere& a, float h, float mu,
                                                 bool ground) {
  namespace f = shared_math::f32;
  const float R = float(a.bottom_radius_m), H = float(a.thickness_m());
  const int w = t.meta.size_mu, nr = t.meta.size_r, n = w / 2;
  const float x_mu = ground ? f::skylut_x_mu_ground(R, h, mu) : f::skylut_x_mu_sky(R, H, h, mu);
  const double sx = double(x_mu) * (n - 1);  // texel position inside the half
  const double sy = double(f::skylut_x_r(R, H, h)) * (nr - 1);
  const int lo = ground ? n : 0;
  const int x0 = lo + std::clamp(int(std::floor(sx)), 0, n - 2), y0 = std::clamp(int(std::floor(sy)), 0, nr - 2);
  std::array<double, 3> out{};
  for (int c = 0; c < 3; ++c) {
    double dxx = 0, dyy = 0;
    for (int x = x0; x <= x0 + 1; ++x)
      for (int y = y0; y <= y0 + 1; ++y) {
        const int xm = std::max(x - 1, lo), xp = std::min(x + 1, lo + n - 1);
        const int ym = std::max(y - 1, 0), yp = std::min(y + 1, nr - 1);
        if (xp - xm == 2) dxx = std::max(dxx, std::abs(double(t.at(xp, y, c)) - 2.0 * t.at(x, y, c) + t.at(xm, y, c)));
        if (yp - ym == 2) dyy = std::max(dyy, std::abs(double(t.at(x, yp, c)) - 2.0 * t.at(x, y, c) + t.at(x, ym, c)));
      }
    out[c] = (dxx + dyy) / 8.0;
  }
  return out;
}

// Optical depth from the camera to the points t_k = k/8 of its ray, k = 1..8, as aerial
// perspective computes it from the table: max(tau(h, mu) - tau(h_t, mu_t), 0); tau(h, mu)
// itself; and the interpolation error of every lookup (`error[0]` the camera's).
struct AlongRay {
  std::array<float, 3> tau0{};
  std::vector<std::array<float, 3>> tau;      // camera -> t_k, k = 1..8
  std::vector<std::array<double, 3>> error;   // interpolation error of the lookups, k = 0..8
};
inline AlongRay optical_depth_along(const runtime_cpp::CpuSampler& cpu, const lut_formats::Table& table, const atmosphere::Atmosphere& a,
                                    const FloatRay& ray) {
  namespace f = shared_math::f32;
  const float R = float(a.bottom_radius_m), H = float(a.thickness_m());
  AlongRay out;
  out.tau0 = cpu.optical_depth(ray.h, ray.mu, ray.ground);
  out.error.push_back(interpolation_error(table, a, ray.h, ray.mu, ray.ground));
  for (int k = 1; k <= 8; ++k) {
    const float t = ray.length * float(k) / 8.0f;
    const float r_t = f::skylut_radius_along_ray(R, ray.h, ray.mu, t);
    const float h_t = std::clamp(f::skylut_altitude_along_ray(R, ray.h, ray.mu, t), 0.0f, H);
    const float mu_t = f::skylut_zenith_cosine_along_ray(R + ray.h, ray.mu, 1.0f, t, r_t);
    const auto tau = cpu.optical_depth(h_t, mu_t, ray.ground);
    std::array<float, 3> d{};
    for (int c = 0; c < 3; ++c) d[c] = std::max(out.tau0[c] - tau[c], 0.0f);
    out.tau.push_back(d);
    out.error.push_back(interpolation_error(table, a, h_t, mu_t, ray.ground));
  }
  return out;
}

// Slack for "the optical depth from the camera does not fall from t_{k-1} to t_k": twice the
// two lookups' interpolation errors (the camera's cancels), plus float rounding of the
// difference (8u of tau(h, mu)) and 1e-6 absolute.
inline double along_ray_slack(const AlongRay& r, int k, int c) {
  return 2.0 * (r.error[std::size_t(k)][c] + r.error[std::size_t(k) + 1][c]) + 8 * 0x1p-24 * r.tau0[c] + 1e-6;
}

}  // namespace skylut::stress
