// The viewer's FPS camera (Smutny 2021's: mouse look, WASD, a speed, jumps to the ground and
// above the atmosphere), in double precision on the CPU.
//
// World frame: the local frame of the start point on the ground, x = north (azimuth 0),
// y = east (azimuth 90 deg), z = up, origin on the ground, the planet's centre at
// (0, 0, -R); the frame of `skylut render` (render/include/skylut/render/camera_rays.hpp), so
// azimuths are compass bearings. The shader gets the camera's altitude and local zenith,
// computed here in double: a float position 6.4e6 m from the centre resolves altitude to
// ~0.5 m only.
#pragma once

#include <array>

namespace skylut::viewer {

using DVec3 = std::array<double, 3>;

struct CameraFrame {
  DVec3 forward{}, right{}, up{};  // orthonormal, world frame; up = the image's up
};

class FpsCamera {
 public:
  explicit FpsCamera(double planet_radius_m = 6360000.0) : radius_m_(planet_radius_m) {}

  void set_planet_radius(double radius_m) { radius_m_ = radius_m; }
  double planet_radius() const { return radius_m_; }

  // Yaw: compass bearing of the view, degrees (wraps to (-180, 180]); pitch: elevation above
  // the world's horizontal plane, clamped to [-89.9, 89.9] so the frame never degenerates.
  void set_orientation(double yaw_deg, double pitch_deg);
  double yaw_deg() const { return yaw_deg_; }
  double pitch_deg() const { return pitch_deg_; }
  // Mouse look: dx to the right turns right (yaw grows), dy down looks down; deg per pixel.
  void look(double dx_px, double dy_px, double deg_per_px = 0.1);

  // Movement in the camera's frame, metres: +forward along the view, +right, +up along the
  // world's z. A position below the ground is put back on it (kMinAltitudeM above).
  void move(double forward_m, double right_m, double up_m);
  static constexpr double kMinAltitudeM = 1.0;

  const DVec3& position() const { return position_; }
  void set_position(const DVec3& p);

  // Above the ground, metres, |position - centre| - R in double.
  double altitude_m() const;
  // Unit vector from the planet's centre to the camera: the local zenith the runtime takes.
  DVec3 local_up() const;
  CameraFrame frame() const;

  // Smutny 2021's buttons: back to the start point `altitude_m` above the ground looking at
  // the horizon towards `yaw_deg`; or far above the atmosphere (view from space): at
  // altitude `altitude_m` over the start point, looking straight down at the planet.
  void jump_to_ground(double altitude_m = 2.0, double yaw_deg = 0.0);
  void jump_to_space(double altitude_m);

  double speed_m_per_s = 100.0;  // WASD speed (the panel's slider; Shift: x10)
  double fov_deg = 70.0;         // horizontal field of view, (1, 170)

 private:
  double radius_m_;
  DVec3 position_{0.0, 0.0, 2.0};
  double yaw_deg_ = 0.0, pitch_deg_ = 0.0;
};

// The altitude of the "view from space" jump for a planet: far enough that the whole disc
// and its atmosphere fit a 70 degree view (the disc then spans about 40 degrees).
double space_view_altitude_m(double bottom_radius_m, double top_radius_m);

// Unit vector towards the sun for an elevation above the horizon and a compass azimuth, in
// the world frame (the sun is at infinity: one direction for every camera position).
DVec3 sun_direction(double elevation_deg, double azimuth_deg);

// The sun animation (sunrise to sunset): the sun moves along the vertical arc through its
// rising azimuth; the path angle runs from kSunPathStartDeg (6 deg below the horizon, civil
// twilight) over the zenith (90) to kSunPathEndDeg (6 deg below the opposite horizon), then
// starts again.
inline constexpr double kSunPathStartDeg = -6.0;
inline constexpr double kSunPathEndDeg = 186.0;
// The path angle `delta_deg` later, wrapped from the end back to the start.
double advance_sun_path(double path_deg, double delta_deg);
struct SunPosition {
  double elevation_deg = 0.0, azimuth_deg = 0.0;
};
// Where the sun is at a path angle: past the zenith the elevation falls again and the
// azimuth is the opposite one, in (-180, 180].
SunPosition sun_on_path(double path_deg, double rising_azimuth_deg);

}  // namespace skylut::viewer
