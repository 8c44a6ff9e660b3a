// The multiple-scattering reference: a Monte Carlo path tracer in the spherical shell, in
// double precision, that estimates each scattering order's radiance with its standard error.
// Transmittances are ratio-tracking estimates against the analytic densities with a constant
// majorant (Novak et al. 2014), vertices are forced collisions along each segment (photons of
// the energy balance: delta tracking, Woodcock et al. 1965), light is gathered at every vertex
// by next-event estimation to the sun, and the ground reflects as a Lambertian surface of the
// atmosphere's `ground_albedo`. Unbiased: the only error is statistical, reported. Each colour channel is
// traced on its own (monochromatic paths). Seeded, so results are reproducible bit for bit
// whatever the thread count. Method and error: docs/reference.md "Multiple scattering".
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::reference {

struct MultipleScatteringOptions {
  long paths = 100000;           // paths per colour channel, >= 1
  std::uint64_t seed = 1;        // the random sequence; the same seed gives the same result
  int max_order = 64;            // orders counted; light of higher orders is dropped (and reported)
  unsigned threads = 0;          // 0: hardware concurrency; at most max_batch_threads()
  // With target_relative_error > 0 the tracer doubles the path count (starting at `paths`)
  // until the standard error of the orders >= 2 is at most this fraction of their radiance
  // in every channel, or max_paths is reached.
  double target_relative_error = 0.0;
  long max_paths = 100000000;
};

// Radiance of one order (or a sum of orders) per channel with the standard error of its mean.
struct OrderEstimate {
  atmosphere::Rgb radiance{};        // (solar irradiance unit) / sr
  atmosphere::Rgb standard_error{};  // one standard deviation of the mean, same unit
};

struct MultipleScatteringSample {
  bool misses_atmosphere = false;     // camera above the top and the ray never enters
  // orders[k - 1]: light scattered exactly k times (air scattering events and ground
  // reflections together) before it reaches the camera; order 1 is single scattering.
  std::vector<OrderEstimate> orders;
  OrderEstimate multiple;             // orders 2 .. max_order together (its own standard error)
  // Three standard errors of `multiple`, relative, the largest over the channels: the true
  // value lies within it with about 99.7 % probability (0 where multiple is exactly 0).
  double multiple_error_estimate = 0.0;
  // Throughput still alive at max_order, relative to the multiple radiance: the light of
  // orders above max_order is at most of this order (0 when every path ended).
  double truncated_fraction = 0.0;
  long paths = 0;                     // per channel
  long density_evaluations = 0;       // cost measure
};

// Flux balance of the whole atmosphere lit by the sun: photons enter through the top over the
// disc facing the sun and are traced until they leave or are absorbed.
struct EnergyBalance {
  double escaped_fraction = 0.0;            // of the entering flux, leaving through the top
  double escaped_standard_error = 0.0;
  double absorbed_air_fraction = 0.0;       // absorbed in the air (absorption, Mie extinction)
  double absorbed_ground_fraction = 0.0;    // absorbed by the ground (1 - albedo)
  double unfinished_fraction = 0.0;         // still travelling after max_order events
  long photons = 0;
};

class MultipleScatteringTracer {
 public:
  // Validates the atmosphere and the options (AtmosphereError / std::invalid_argument).
  MultipleScatteringTracer(const atmosphere::Atmosphere& atmosphere, MultipleScatteringOptions options = {});

  MultipleScatteringSample evaluate(const Geometry& geometry) const;

  // Photons per channel of `options.paths`, the sun at `sun_zenith_deg`; channel 0..2.
  EnergyBalance energy_balance(double sun_zenith_deg, int channel) const;

  const MultipleScatteringOptions& options() const { return options_; }

 private:
  atmosphere::Atmosphere atmosphere_;
  MultipleScatteringOptions options_;
};

}  // namespace skylut::reference
