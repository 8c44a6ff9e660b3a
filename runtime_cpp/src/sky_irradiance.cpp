// The CPU sampler's irradiance functions (cpu_sampler.hpp), computing what the GLSL runtime's
// skylut_sky_irradiance and skylut_sun_irradiance compute, from the same quadrature nodes.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut_math/hemisphere_nodes.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::runtime_cpp {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

atmosphere::Rgb CpuSampler::sun_irradiance(double altitude_m, double sun_zenith_deg, double normal_zenith_deg,
                                           double normal_azimuth_deg) const {
  const double facing = shared_math::cosine_between_deg(normal_zenith_deg, normal_azimuth_deg, sun_zenith_deg, 0.0);
  atmosphere::Rgb out{};
  if (facing <= 0.0) return out;
  // The sun's ray is a view ray towards the sun: its transmittance, 0 where it hits the ground.
  const SampledSky sun = sample_transmittance(altitude_m, sun_zenith_deg);
  if (sun.hits_ground) return out;
  for (int c = 0; c < 3; ++c) out[c] = atmosphere_.solar_irradiance[c] * sun.transmittance[c] * facing;
  return out;
}

atmosphere::Rgb CpuSampler::sky_irradiance(double altitude_m, double sun_zenith_deg, double normal_zenith_deg,
                                           double normal_azimuth_deg, int zenith_nodes, int azimuth_nodes) const {
  const int nk = zenith_nodes > 0 ? zenith_nodes : SKYLUT_IRRADIANCE_ZENITH_NODES;
  const int nj = azimuth_nodes > 0 ? azimuth_nodes : SKYLUT_IRRADIANCE_AZIMUTH_NODES;
  const double R = atmosphere_.bottom_radius_m;
  const double r = R + std::max(altitude_m, 0.0);
  const double mu_s = std::cos(sun_zenith_deg * kDeg);
  const bool ground_reflects = atmosphere_.ground_albedo != atmosphere::Rgb{0, 0, 0};
  atmosphere::Rgb e{};
  for (const auto& node : shared_math::irradiance_nodes(normal_zenith_deg, normal_azimuth_deg, nk, nj,
                                                              shared_math::f64::skylut_horizon_mu(R, r - R))) {
    const SampledSky sky = sample(altitude_m, node.view_zenith_deg, sun_zenith_deg, node.azimuth_deg);
    atmosphere::Rgb l = sky.radiance;
    if (sky.hits_ground && ground_reflects) {
      // The point hit: distance d to the ground, the sun's zenith cosine there.
      const double mu = std::cos(node.view_zenith_deg * kDeg);
      const double nu = shared_math::cosine_between_deg(node.view_zenith_deg, node.azimuth_deg, sun_zenith_deg, 0.0);
      const double d = shared_math::f64::skylut_distance_to_ground(R, r - R, mu);
      const double mu_s_ground = shared_math::f64::skylut_zenith_cosine_at_distance(R, r - R, mu, mu_s, nu, d);
      const atmosphere::Rgb sun = sun_irradiance(0.0, std::acos(mu_s_ground) / kDeg, 0.0, 0.0);
      for (int c = 0; c < 3; ++c)
        l[c] += sky.transmittance[c] * atmosphere_.ground_albedo[c] / std::numbers::pi * sun[c];
    }
    for (int c = 0; c < 3; ++c) e[c] += node.weight_sr * l[c];
  }
  return e;
}

std::vector<atmosphere::Rgb> ground_sky_irradiance(const CpuSampler& sampler, double mu_s_lo, int count) {
  if (count < 2 || !(mu_s_lo >= -1.0 && mu_s_lo < 1.0))
    throw std::invalid_argument("ground_sky_irradiance: count = " + std::to_string(count) + ", mu_s_lo = " +
                                std::to_string(mu_s_lo) + "; allowed: count >= 2, -1 <= mu_s_lo < 1");
  std::vector<atmosphere::Rgb> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double mu_s = mu_s_lo + (1.0 - mu_s_lo) * i / (count - 1);
    out.push_back(sampler.sky_irradiance(0.0, std::acos(std::clamp(mu_s, -1.0, 1.0)) / kDeg, 0.0, 0.0));
  }
  return out;
}

}  // namespace skylut::runtime_cpp
