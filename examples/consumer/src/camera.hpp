// The engine's camera: a pinhole whose view ray through each pixel gives the three cosines the
// runtime's scalar overloads take. Computed in double on the CPU and rounded once, so the GPU
// gets the same floats `skylut render` gives its shader for the same view (the frame and the
// projection are docs/cli.md's "skylut render" contract; an engine that builds its rays in the
// shader calls the vec3 overloads instead, docs/integrating.md).
#pragma once

#include <vector>

namespace consumer {

// Local frame at the camera: z the zenith, x azimuth 0 (north), y azimuth 90 deg (east).
struct Camera {
  int width_px = 96, height_px = 64;
  double altitude_m = 2.0;       // above the ground
  double view_zenith_deg = 85.0; // image centre
  double view_azimuth_deg = 0.0; // image centre, compass bearing
  double fov_deg = 90.0;         // horizontal
};

struct Sun {
  double zenith_deg = 60.0;
  double azimuth_deg = 0.0;
};

// One pixel's ray: the runtime's mu (view zenith), mu_s (sun zenith), nu (view-sun).
struct RayCosines {
  float mu = 1, mu_s = 1, nu = 1;
};

// Every pixel's cosines, row 0 at the top, x to the right.
std::vector<RayCosines> pixel_cosines(const Camera& camera, const Sun& sun);

}  // namespace consumer
