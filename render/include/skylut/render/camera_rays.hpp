// The cameras of `skylut render`: one view direction per pixel, computed in double on the CPU,
// and the two forms it is evaluated in (a GPU SkyQuery and a reference Geometry), so that the
// GPU image and the reference image see exactly the same rays. Conventions: docs/cli.md
// "skylut render".
//
// Local frame at the camera: z = the local zenith, x = azimuth 0 (north), y = azimuth 90 deg
// (east); a direction with zenith angle theta and azimuth phi is
// (sin theta cos phi, sin theta sin phi, cos theta), so azimuths are compass bearings
// (clockwise from north seen from above). The sun's azimuth is measured the same way.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "skylut/render/gpu_sky.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::render {

enum class Projection {
  perspective,  // pinhole; fov_deg = horizontal field of view, (0, 180) exclusive
  fisheye,      // equidistant, image circle inscribed in the image; fov_deg = full angle
                // across the circle, (0, 360]
};
const char* to_string(Projection projection);  // "perspective", "fisheye"

inline constexpr int kMaxImageSizePx = 8192;  // per side

struct Camera {
  Projection projection = Projection::perspective;
  int width_px = 640, height_px = 360;  // 1 .. kMaxImageSizePx
  double altitude_m = 0.0;              // above the ground, >= 0
  double view_zenith_deg = 90.0;        // image centre, [0, 180]
  double view_azimuth_deg = 0.0;        // image centre, [-360, 360]
  double fov_deg = 90.0;                // see Projection
};

struct Sun {
  double zenith_deg = 0.0;   // [0, 180]
  double azimuth_deg = 0.0;  // [-360, 360]
};

// Throw std::invalid_argument naming the option as `skylut render` spells it (--width,
// --fov, ...), the value and the allowed range.
void validate_camera(const Camera& camera);
void validate_sun(const Sun& sun);

using Vec3 = std::array<double, 3>;

// One pixel's view ray. Pixels are addressed from the top-left corner, x to the right, y down.
struct PixelRay {
  int x_px = 0, y_px = 0;
  Vec3 direction{};               // unit vector in the local frame
  double view_zenith_deg = 0.0;   // of `direction`, [0, 180]
  double view_azimuth_deg = 0.0;  // of `direction`, (-180, 180]
};

// The view direction through the centre of pixel (x_px, y_px); nullopt for a fisheye pixel
// outside the image circle. Image up points towards the zenith (for view zenith 0 or 180, the
// direction the camera was tilted from, i.e. the image top is towards azimuth
// view_azimuth + 180 when looking straight up).
std::optional<Vec3> pixel_direction(const Camera& camera, int x_px, int y_px);

// Every pixel that has a ray, row by row from the top.
std::vector<PixelRay> camera_rays(const Camera& camera);

// The unit vector towards the sun in the local frame.
Vec3 sun_direction(const Sun& sun);

// The same ray as the GPU takes it: cosines computed in double, then rounded to float.
render::SkyQuery sky_query(const Camera& camera, const Sun& sun, const PixelRay& ray);

// The same ray as the reference takes it (azimuth = view azimuth - sun azimuth in
// (-180, 180]); its view-sun cosine equals sky_query's nu to ~1e-16.
reference::Geometry reference_geometry(const Camera& camera, const Sun& sun, const PixelRay& ray);

}  // namespace skylut::render
