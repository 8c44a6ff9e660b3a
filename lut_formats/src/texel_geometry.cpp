#include "skylut/lut_formats/texel_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "skylut_math/shared_math.hpp"

namespace skylut::lut_formats {
namespace sm = shared_math::f64;

namespace {
// Unit coordinate of texel i's centre on an axis of n texels: i / (n - 1).
double unit_of_texel(int i, int n) { return n > 1 ? double(i) / double(n - 1) : 0.0; }
}  // namespace

std::vector<ViewTexel> view_texels(const atmosphere::Atmosphere& a, int size_r, int size_mu, double h_min, double h_max,
                                   ViewAxis axis) {
  const double R = a.bottom_radius_m, H = a.thickness_m();
  if (h_max < 0.0) h_max = H;
  const int half = size_mu / 2;
  std::vector<ViewTexel> out;
  out.reserve(static_cast<std::size_t>(size_r) * size_mu);
  for (int i_r = 0; i_r < size_r; ++i_r) {
    const double h = sm::skylut_altitude_from_x_r_domain(R, unit_of_texel(i_r, size_r), h_min, h_max);
    for (int i = 0; i < size_mu; ++i) {
      const bool ground = i >= half;
      const double y = unit_of_texel(ground ? i - half : i, half);
      const bool multiple = axis == ViewAxis::multiple;
      // The multiple component's ground half warps x (skylut_mu_ground_multiple_from_x).
      const double x = ground && multiple ? 1.0 - (1.0 - y) * (1.0 - y) : y;
      const double mu = ground     ? sm::skylut_mu_ground_from_x(R, h, x)
                        : multiple ? sm::skylut_mu_sky_multiple_from_x(R, H, h, y)
                                   : sm::skylut_mu_sky_from_x(R, H, h, y);
      // The ground half's ray length straight from its definition, d = d_min + (1 - x)(d_max - d_min),
      // so the horizon texel ends exactly at the tangent point.
      const double length = ground ? h + (1.0 - x) * (sm::skylut_rho(R, h) - h)
                                   : sm::skylut_distance_to_top(R, H, h, mu);
      out.push_back({h, mu, ground, length});
    }
  }
  return out;
}

std::vector<double> scattering_mu_s(const atmosphere::Atmosphere& a, int size_r, int size_mu_s, double h_min,
                                    double h_max, double mu_s_lo, double mu_s_hi) {
  const double R = a.bottom_radius_m, H = a.thickness_m();
  if (h_max < 0.0) h_max = H;
  const double x_lo = sm::skylut_sun_axis_lo(R, H, h_min, mu_s_lo), x_hi = sm::skylut_sun_axis_hi(R, H, h_max, mu_s_hi);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(size_r) * size_mu_s);
  for (int i_r = 0; i_r < size_r; ++i_r) {
    // The altitude exactly as view_texels() computes it: the sun axis is relative to this
    // altitude's horizon (mapping version 2).
    const double h = sm::skylut_altitude_from_x_r_domain(R, unit_of_texel(i_r, size_r), h_min, h_max);
    for (int i = 0; i < size_mu_s; ++i)
      out.push_back(mu_s_lo == mu_s_hi ? mu_s_hi  // a fixed sun: the sun itself
                                       : sm::skylut_mu_s_from_x_domain(R, H, h, unit_of_texel(i, size_mu_s), x_lo, x_hi));
  }
  return out;
}

std::vector<double> multiple_scattering_mu_s(int size_r, int size_mu_s, SunCosineRange range) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(size_r) * size_mu_s);
  for (int i_r = 0; i_r < size_r; ++i_r)
    for (int i = 0; i < size_mu_s; ++i)
      out.push_back(sm::skylut_mu_s_multiple_from_x(unit_of_texel(i, size_mu_s), range.lo, range.hi));
  return out;
}

TexelAngles texel_angles(double altitude_m, double mu, double mu_s, double nu) {
  const double s = std::sqrt(std::max(0.0, (1 - mu * mu) * (1 - mu_s * mu_s)));
  const double cos_az = s > 0 ? std::clamp((nu - mu * mu_s) / s, -1.0, 1.0) : 1.0;
  const double deg = 180.0 / std::numbers::pi;
  return {altitude_m, std::acos(mu) * deg, std::acos(mu_s) * deg, std::acos(cos_az) * deg};
}

double scattering_nu(int i_nu, int size_nu, double mu, double mu_s) {
  return sm::skylut_nu_from_x(mu, mu_s, double(i_nu) / double(size_nu - 1));
}

}  // namespace skylut::lut_formats
