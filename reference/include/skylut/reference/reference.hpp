// The double-precision reference: transmittance and single-scattering radiance of an
// atmosphere (Nishita et al. 1993) integrated to a requested relative tolerance, with an error
// estimate that bounds the true error. Everything skylut claims about accuracy is measured
// against this. Method and error analysis: docs/reference.md.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"

namespace skylut::reference {

// A view geometry, the arguments of `skylut eval`. Angles in degrees.
struct Geometry {
  double altitude_m = 0.0;       // camera altitude above the ground; < 0 is clamped to 0
  double view_zenith_deg = 0.0;  // angle between the view direction and the zenith, [0, 180]
  double sun_zenith_deg = 0.0;   // angle between the direction to the sun and the zenith, [0, 180]
  double azimuth_deg = 0.0;      // view azimuth minus sun azimuth, [-360, 360]
};

// Throws std::invalid_argument naming the field, value and allowed range.
void validate_geometry(const Geometry& geometry);

// Cosine of the view-sun angle: cos(vz) cos(sz) + sin(vz) sin(sz) cos(azimuth).
double view_sun_cosine(const Geometry& geometry);

struct SkySample {
  bool hits_ground = false;          // the view ray ends on the ground
  bool misses_atmosphere = false;    // camera above the top and the ray never enters
  bool altitude_clamped = false;     // camera was below the ground and was moved to h = 0
  atmosphere::Rgb transmittance{1, 1, 1};        // camera to the ray's end (ground or top), dimensionless
  atmosphere::Rgb rayleigh{};                    // single-scattered radiance, phase and solar irradiance
  atmosphere::Rgb mie{};                         //   applied, in (solar irradiance unit) / sr
  atmosphere::Rgb radiance{};                    // rayleigh + mie
  double error_estimate = 0.0;       // bound on the relative error of every channel above
  long evaluations = 0;              // density evaluations spent (cost measure)
  bool converged = true;             // false if an interval cap was hit (estimate still valid)
};

// Column (number) density along a segment, in metres of ground-density air: multiply by an
// extinction coefficient (1/m) to get the optical depth.
struct ColumnDensity {
  double rayleigh_m = 0.0;
  double mie_m = 0.0;
  double abs_error_rayleigh_m = 0.0;
  double abs_error_mie_m = 0.0;
  long evaluations = 0;  // density evaluations spent
  double absorption_m = 0.0;            // of the absorbing layer (atmosphere `absorption`)
  double abs_error_absorption_m = 0.0;
};

struct ReferenceOptions {
  double tolerance = 1e-6;  // requested relative error of every returned channel, [1e-12, 0.1]
};

class ReferenceIntegrator {
 public:
  // Validates the atmosphere and the options (throws AtmosphereError / std::invalid_argument).
  ReferenceIntegrator(const atmosphere::Atmosphere& atmosphere, ReferenceOptions options = {});

  SkySample evaluate(const Geometry& geometry) const;

  // Column density from a point at `altitude_m` along a ray with zenith cosine `mu` over
  // `length_m` metres. The segment must stay inside the shell (not pass below the ground).
  // `abs_tolerance_m` bounds the absolute error of each component (0: derived from the
  // integrator tolerance and the atmosphere's largest extinction).
  ColumnDensity column_density(double altitude_m, double mu, double length_m,
                               double abs_tolerance_m = 0.0) const;

  // Transmittance exp(-optical depth) along the same kind of segment.
  atmosphere::Rgb transmittance(double altitude_m, double mu, double length_m) const;

  const atmosphere::Atmosphere& atmosphere() const { return atmosphere_; }
  const ReferenceOptions& options() const { return options_; }

  // Relative density of the absorbing layer at an altitude (0 without one), dimensionless.
  double absorption_density(double altitude_m) const;

 private:
  // Appends the distances in (0, length_m) where the ray crosses a kink of the absorbing
  // layer's profile.
  void add_kink_cuts(double altitude_m, double mu, double length_m, std::vector<double>& cuts) const;

  atmosphere::Atmosphere atmosphere_;
  ReferenceOptions options_;
  double inv_scale_height_rayleigh_ = 0.0;  // 1/m
  double inv_scale_height_mie_ = 0.0;       // 1/m
  // The absorbing layer's profile in shared_math's skylut_profile_density form.
  double absorption_inv_scale_height_per_m_ = 0.0;
  double absorption_tent_center_m_ = 0.0;
  double absorption_tent_inv_half_width_per_m_ = 0.0;
  double inner_abs_tol_absorption_m_ = 0.0;
  // Absolute column-density tolerance (m) per component for inner integrals, chosen so that
  // each inner integral contributes at most kInnerShare * tolerance to any optical depth.
  double inner_abs_tol_rayleigh_m_ = 0.0;
  double inner_abs_tol_mie_m_ = 0.0;
};

// The most threads evaluate_batch accepts: 4 x std::thread::hardware_concurrency() (4 x 1
// where that is unknown). The work is CPU-bound, so more threads than that only cost memory
// (a stack each) and risk failing to start.
unsigned max_batch_threads();

// Evaluates many geometries on `threads` threads (0: hardware concurrency; above
// max_batch_threads(): std::invalid_argument). A thread that cannot be started (a resource
// limit) stops the work: the threads already running are joined and std::runtime_error says
// how many started. Results are in
// input order and identical to evaluate() one by one. `progress(done, total)` is called from
// the calling thread about every 0.5 s.
std::vector<SkySample> evaluate_batch(const ReferenceIntegrator& integrator,
                                      std::span<const Geometry> geometries, unsigned threads = 0,
                                      const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace skylut::reference
