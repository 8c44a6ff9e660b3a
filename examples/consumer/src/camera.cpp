#include "camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace consumer {
namespace {

using Vec3 = std::array<double, 3>;

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// Zenith angle theta, azimuth phi: (sin theta cos phi, sin theta sin phi, cos theta).
Vec3 direction(double zenith_rad, double azimuth_rad) {
  return {std::sin(zenith_rad) * std::cos(azimuth_rad), std::sin(zenith_rad) * std::sin(azimuth_rad),
          std::cos(zenith_rad)};
}

}  // namespace

std::vector<RayCosines> pixel_cosines(const Camera& c, const Sun& sun) {
  const double theta = radians(c.view_zenith_deg), phi = radians(c.view_azimuth_deg);
  const Vec3 forward = direction(theta, phi);
  // Right is horizontal (azimuth phi + 90 deg), up is towards the zenith: image up stays up.
  const Vec3 right = {-std::sin(phi), std::cos(phi), 0.0};
  const Vec3 up = {-std::cos(theta) * std::cos(phi), -std::cos(theta) * std::sin(phi), std::sin(theta)};
  const Vec3 s = direction(radians(sun.zenith_deg), radians(sun.azimuth_deg));
  // The image plane at distance 1; its half width spans tan(fov / 2), pixels are square.
  const double plane_per_px = std::tan(0.5 * radians(c.fov_deg)) / (0.5 * c.width_px);

  std::vector<RayCosines> out;
  out.reserve(static_cast<std::size_t>(c.width_px) * static_cast<std::size_t>(c.height_px));
  for (int y = 0; y < c.height_px; ++y)
    for (int x = 0; x < c.width_px; ++x) {
      // Pixel centre from the image centre, in pixels, v upwards.
      const double u = x + 0.5 - 0.5 * c.width_px;
      const double v = 0.5 * c.height_px - (y + 0.5);
      Vec3 d{};
      for (int k = 0; k < 3; ++k) d[k] = forward[k] + plane_per_px * (u * right[k] + v * up[k]);
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (double& dk : d) dk /= n;
      const double nu = std::clamp(d[0] * s[0] + d[1] * s[1] + d[2] * s[2], -1.0, 1.0);
      out.push_back({static_cast<float>(d[2]), static_cast<float>(s[2]), static_cast<float>(nu)});
    }
  return out;
}

}  // namespace consumer
