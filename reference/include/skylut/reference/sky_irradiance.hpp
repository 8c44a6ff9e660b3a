// Irradiance from the sky on a surface, from the reference's single-scattering radiance
// integrated over the hemisphere around the surface's normal (the quadrature of
// shared_math/skylut_math/hemisphere_quadrature.glsl, refined until it converges), in double
// precision: what the samplers' sky_irradiance is measured against (docs/reference.md "Sky
// irradiance").
#pragma once

#include <functional>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/reference/multiple_scattering.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::reference {

// A surface at an altitude, its normal given by zenith angle and azimuth from the sun's
// (degrees), the sun at sun_zenith_deg.
struct SurfaceGeometry {
  double altitude_m = 0.0;
  double sun_zenith_deg = 0.0;
  double normal_zenith_deg = 0.0;   // 0: a horizontal surface facing up
  double normal_azimuth_deg = 0.0;
};

struct SkyIrradianceOptions {
  double tolerance = 1e-4;  // relative change between two refinements that ends them, (0, 0.1]
  int start_zenith_nodes = 8, start_azimuth_nodes = 16;  // the first rule; each refinement doubles both
  int max_zenith_nodes = 128;                             // the refinement stops here (converged false)
  unsigned threads = 0;                                   // evaluate_batch's
  // Called before each rule is evaluated (its node counts), e.g. for progress.
  std::function<void(int zenith_nodes, int azimuth_nodes)> on_rule;
};

struct SkyIrradiance {
  // The sky's irradiance on the surface (no direct sun) in the unit of the solar irradiance:
  // single scattering, plus the ground's Lambertian reflection of direct sunlight seen along
  // rays that hit it (ground_albedo; the ground's own sky light is not reflected), exactly as the
  // samplers' sky_irradiance defines it.
  atmosphere::Rgb irradiance{};
  // Bound on the relative error of every channel: the change from the previous rule plus the
  // reference's own tolerance per ray (a rule that converges spectrally is far closer than the
  // change from the coarser one; docs/reference.md).
  double error_estimate = 0.0;
  int zenith_nodes = 0, azimuth_nodes = 0;  // of the rule returned
  bool converged = true;                    // false: max_zenith_nodes reached first
  atmosphere::Rgb sun_irradiance{};         // direct sunlight on the surface, E T max(cos, 0)
};

// The multiple scattering (orders >= 2) of the sky's irradiance on a surface facing away from
// the ground (its hemisphere holds no ground ray: normal_zenith_deg 0 on or above the ground):
// the Monte Carlo reference's radiance (MultipleScatteringTracer, `options.paths` per channel
// at each node) summed with the rule's weights at one rule. Each node is traced with its own
// seed (options.seed + node index), so the nodes' errors are independent and the standard error
// is sqrt(sum w_i^2 se_i^2). std::invalid_argument for a surface that sees the ground (its
// ground reflections would be counted in the tracer's orders and in sky_irradiance's ground
// term alike).
struct MultipleSkyIrradiance {
  atmosphere::Rgb irradiance{};        // orders >= 2, unit of the solar irradiance
  atmosphere::Rgb standard_error{};    // one standard deviation, same unit
  long paths_per_node = 0;
  int nodes = 0;
};
MultipleSkyIrradiance multiple_sky_irradiance(const atmosphere::Atmosphere& atmosphere, const SurfaceGeometry& surface,
                                              const MultipleScatteringOptions& options, int zenith_nodes,
                                              int azimuth_nodes);

// The quadrature at one rule (zenith_nodes x azimuth_nodes), no refinement.
atmosphere::Rgb sky_irradiance_at_rule(const ReferenceIntegrator& integrator, const SurfaceGeometry& surface,
                                       int zenith_nodes, int azimuth_nodes, unsigned threads = 0);

// Refined until two successive rules agree within options.tolerance in every channel.
SkyIrradiance sky_irradiance(const ReferenceIntegrator& integrator, const SurfaceGeometry& surface,
                             const SkyIrradianceOptions& options = {});

}  // namespace skylut::reference
