// Pixel -> view direction for the perspective and fisheye cameras, all in double.
#include "skylut/render/camera_rays.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace skylut::render {
namespace {

double radians(double deg) { return deg * std::numbers::pi / 180.0; }
double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

// Largest accepted camera altitude: ~150 planet radii, far enough for a whole-planet view and
// small enough that float altitudes on the GPU still resolve the atmosphere (ulp ~ 64 m).
constexpr double kMaxAltitudeM = 1e9;

[[noreturn]] void reject(const std::string& option, double value, const std::string& range) {
  std::ostringstream msg;
  msg.precision(17);
  msg << option << " = " << value << " is out of range; allowed: " << range;
  throw std::invalid_argument(msg.str());
}

void require_closed(const std::string& option, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {  // also rejects NaN
    std::ostringstream range;
    range << "[" << lo << ", " << hi << "]";
    reject(option, value, range.str());
  }
}

Vec3 spherical(double zenith_rad, double azimuth_rad) {
  return {std::sin(zenith_rad) * std::cos(azimuth_rad), std::sin(zenith_rad) * std::sin(azimuth_rad),
          std::cos(zenith_rad)};
}

Vec3 normalized(const Vec3& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// Angle difference wrapped to (-180, 180] degrees.
double wrap_deg(double a) {
  double w = std::remainder(a, 360.0);  // [-180, 180]
  if (w <= -180.0) w += 360.0;
  return w;
}

}  // namespace

const char* to_string(Projection projection) {
  switch (projection) {
    case Projection::perspective: return "perspective";
    case Projection::fisheye: return "fisheye";
  }
  return "?";
}

void validate_camera(const Camera& c) {
  const std::string size_range = "an integer from 1 to " + std::to_string(kMaxImageSizePx);
  if (c.width_px < 1 || c.width_px > kMaxImageSizePx) reject("--width", c.width_px, size_range);
  if (c.height_px < 1 || c.height_px > kMaxImageSizePx) reject("--height", c.height_px, size_range);
  require_closed("--camera-altitude", c.altitude_m, 0.0, kMaxAltitudeM);
  require_closed("--view-zenith", c.view_zenith_deg, 0.0, 180.0);
  require_closed("--view-azimuth", c.view_azimuth_deg, -360.0, 360.0);
  if (c.projection == Projection::perspective) {
    // 180 deg would put the image edges at infinity on the image plane.
    if (!(c.fov_deg > 0.0 && c.fov_deg < 180.0))
      reject("--fov", c.fov_deg, "(0, 180) degrees for --projection perspective (exclusive)");
  } else if (!(c.fov_deg > 0.0 && c.fov_deg <= 360.0)) {
    reject("--fov", c.fov_deg, "(0, 360] degrees for --projection fisheye");
  }
}

void validate_sun(const Sun& s) {
  require_closed("--sun-zenith", s.zenith_deg, 0.0, 180.0);
  require_closed("--sun-azimuth", s.azimuth_deg, -360.0, 360.0);
}

std::optional<Vec3> pixel_direction(const Camera& c, int x_px, int y_px) {
  const double theta = radians(c.view_zenith_deg), phi = radians(c.view_azimuth_deg);
  const Vec3 forward = spherical(theta, phi);
  // right: horizontal, towards azimuth phi + 90 deg; up: -d(forward)/d(theta), towards the
  // zenith. Defined from phi alone, so they stay valid when looking straight up or down.
  const Vec3 right = {-std::sin(phi), std::cos(phi), 0.0};
  const Vec3 up = {-std::cos(theta) * std::cos(phi), -std::cos(theta) * std::sin(phi), std::sin(theta)};
  // Pixel centre relative to the image centre, in pixels, +v upwards.
  const double u = x_px + 0.5 - 0.5 * c.width_px;
  const double v = 0.5 * c.height_px - (y_px + 0.5);
  Vec3 d{};
  if (c.projection == Projection::perspective) {
    // Image plane at distance 1: the half width spans tan(fov / 2); square pixels.
    const double plane_per_px = std::tan(0.5 * radians(c.fov_deg)) / (0.5 * c.width_px);
    for (int k = 0; k < 3; ++k) d[k] = forward[k] + plane_per_px * (u * right[k] + v * up[k]);
    d = normalized(d);
  } else {
    // Equidistant: the angle from the centre grows linearly with the radius; the circle of
    // radius min(width, height) / 2 spans fov / 2.
    const double radius_px = 0.5 * std::min(c.width_px, c.height_px);
    const double rho_px = std::hypot(u, v);
    if (rho_px > radius_px) return std::nullopt;
    const double alpha = rho_px / radius_px * 0.5 * radians(c.fov_deg);
    if (rho_px == 0.0) return forward;
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    for (int k = 0; k < 3; ++k) d[k] = ca * forward[k] + sa * (u * right[k] + v * up[k]) / rho_px;
    d = normalized(d);
  }
  return d;
}

std::vector<PixelRay> camera_rays(const Camera& c) {
  std::vector<PixelRay> rays;
  rays.reserve(static_cast<std::size_t>(c.width_px) * static_cast<std::size_t>(c.height_px));
  for (int y = 0; y < c.height_px; ++y)
    for (int x = 0; x < c.width_px; ++x) {
      const auto d = pixel_direction(c, x, y);
      if (!d) continue;
      PixelRay r;
      r.x_px = x;
      r.y_px = y;
      r.direction = *d;
      // atan2 rather than acos: well conditioned at the zenith and the nadir too.
      r.view_zenith_deg = degrees(std::atan2(std::hypot((*d)[0], (*d)[1]), (*d)[2]));
      r.view_azimuth_deg = wrap_deg(degrees(std::atan2((*d)[1], (*d)[0])));
      rays.push_back(r);
    }
  return rays;
}

Vec3 sun_direction(const Sun& sun) { return spherical(radians(sun.zenith_deg), radians(sun.azimuth_deg)); }

render::SkyQuery sky_query(const Camera& camera, const Sun& sun, const PixelRay& ray) {
  const Vec3 s = sun_direction(sun);
  const Vec3& d = ray.direction;
  const double nu = std::clamp(d[0] * s[0] + d[1] * s[1] + d[2] * s[2], -1.0, 1.0);
  render::SkyQuery q;
  q.altitude_m = static_cast<float>(camera.altitude_m);
  q.mu = static_cast<float>(d[2]);
  q.mu_s = static_cast<float>(s[2]);
  q.nu = static_cast<float>(nu);
  q.distance_m = render::kWholeRay;
  return q;
}

reference::Geometry reference_geometry(const Camera& camera, const Sun& sun, const PixelRay& ray) {
  return reference::Geometry{camera.altitude_m, ray.view_zenith_deg, sun.zenith_deg,
                  wrap_deg(ray.view_azimuth_deg - sun.azimuth_deg)};
}

}  // namespace skylut::render
