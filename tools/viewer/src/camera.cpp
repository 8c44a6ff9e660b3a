// The FPS camera (viewer_camera.hpp), double precision throughout.
#include "skylut/viewer/viewer_camera.hpp"

#include <algorithm>
#include <cmath>

namespace skylut::viewer {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kMaxPitchDeg = 89.9;  // keeps forward off the world's z (a defined right)

DVec3 add(const DVec3& a, const DVec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
DVec3 scale(const DVec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const DVec3& a, const DVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
DVec3 cross(const DVec3& a, const DVec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
DVec3 normalize(const DVec3& a) { return scale(a, 1.0 / std::sqrt(dot(a, a))); }

double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

}  // namespace

void FpsCamera::set_orientation(double yaw_deg, double pitch_deg) {
  yaw_deg_ = wrap_deg(yaw_deg);
  pitch_deg_ = std::clamp(pitch_deg, -kMaxPitchDeg, kMaxPitchDeg);
}

void FpsCamera::look(double dx_px, double dy_px, double deg_per_px) {
  set_orientation(yaw_deg_ + dx_px * deg_per_px, pitch_deg_ - dy_px * deg_per_px);
}

CameraFrame FpsCamera::frame() const {
  const double y = yaw_deg_ * kDeg, p = pitch_deg_ * kDeg;
  CameraFrame f;
  f.forward = {std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p)};
  // The frame (north, east, up) is left-handed, so right = up x forward: looking north,
  // east is on the right.
  f.right = normalize(cross(DVec3{0, 0, 1}, f.forward));
  f.up = cross(f.forward, f.right);
  return f;
}

void FpsCamera::move(double forward_m, double right_m, double up_m) {
  const CameraFrame f = frame();
  DVec3 p = add(position_, scale(f.forward, forward_m));
  p = add(p, scale(f.right, right_m));
  p = add(p, DVec3{0, 0, up_m});
  set_position(p);
}

void FpsCamera::set_position(const DVec3& p) {
  position_ = p;
  // Under the ground: back onto the sphere of radius R + kMinAltitudeM along the same
  // direction from the centre (the runtime would clamp too; this keeps the camera visible).
  const DVec3 from_centre = {p[0], p[1], p[2] + radius_m_};
  const double r = std::sqrt(dot(from_centre, from_centre));
  if (r < radius_m_ + kMinAltitudeM) {
    const DVec3 dir = r > 0 ? scale(from_centre, 1.0 / r) : DVec3{0, 0, 1};
    const DVec3 c = scale(dir, radius_m_ + kMinAltitudeM);
    position_ = {c[0], c[1], c[2] - radius_m_};
  }
}

double FpsCamera::altitude_m() const {
  // (x, y, z + R): z + R loses nothing for |z| << R in double (1e-9 m at 6.4e6 m).
  const DVec3 from_centre = {position_[0], position_[1], position_[2] + radius_m_};
  return std::sqrt(dot(from_centre, from_centre)) - radius_m_;
}

DVec3 FpsCamera::local_up() const {
  return normalize(DVec3{position_[0], position_[1], position_[2] + radius_m_});
}

void FpsCamera::jump_to_ground(double altitude_m, double yaw_deg) {
  position_ = {0.0, 0.0, std::max(altitude_m, kMinAltitudeM)};
  set_orientation(yaw_deg, 0.0);
}

void FpsCamera::jump_to_space(double altitude_m) {
  position_ = {0.0, 0.0, altitude_m};
  set_orientation(yaw_deg_, -kMaxPitchDeg);
}

double space_view_altitude_m(double bottom_radius_m, double top_radius_m) {
  // The disc's angular radius is asin(R / (R + h)): h = 2 R gives asin(1/3) = 19.5 deg, a
  // 39 degree disc in the 70 degree view, with room for the atmosphere's rim around it.
  return std::max(2.0 * bottom_radius_m, 1.5 * (top_radius_m - bottom_radius_m));
}

DVec3 sun_direction(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * kDeg, a = azimuth_deg * kDeg;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

double advance_sun_path(double path_deg, double delta_deg) {
  const double span = kSunPathEndDeg - kSunPathStartDeg;
  double p = std::fmod(path_deg + delta_deg - kSunPathStartDeg, span);
  if (p < 0) p += span;
  return kSunPathStartDeg + p;
}

SunPosition sun_on_path(double path_deg, double rising_azimuth_deg) {
  if (path_deg <= 90.0) return {path_deg, wrap_deg(rising_azimuth_deg)};
  return {180.0 - path_deg, wrap_deg(rising_azimuth_deg + 180.0)};
}

}  // namespace skylut::viewer
