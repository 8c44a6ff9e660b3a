// The multiple-scattering benchmark behind `skylut bench --multiple-scattering`
// (docs/benchmarks.md "Multiple scattering"): for each bake method (none, approx, orders) its
// bake kernel time and its error against the full sky of the reference (single scattering
// plus the Monte Carlo multiple scattering) on a sun-up set and a twilight set.
#pragma once

#include <string>
#include <vector>

#include "skylut/bench/bench_suite.hpp"

namespace skylut::bench {

struct MultipleScatteringRow {
  std::string method;                  // "none", "approx", "orders"
  int orders = 0;                      // orders: the highest order computed
  double bake_kernel_s = 0;            // best of bake_runs, all kernels
  double multiple_scattering_kernel_s = 0;
  ErrorStats sun_up, twilight;         // total radiance against the full reference
};

struct MultipleScatteringBench {
  RunInfo info;
  long paths = 0;                      // Monte Carlo paths per channel and geometry
  std::size_t sun_up_geometries = 0, twilight_geometries = 0;
  // The reference's own error: 3 standard errors of its multiple scattering over the total
  // (floored as the errors are), median over each set.
  double reference_3sigma_sun_up = 0, reference_3sigma_twilight = 0;
  std::vector<MultipleScatteringRow> rows;
};

inline constexpr const char* kMultipleScatteringBeginMarker = "<!-- skylut bench multiple-scattering begin -->";
inline constexpr const char* kMultipleScatteringEndMarker = "<!-- skylut bench multiple-scattering end -->";

// The sets: sun up, camera altitudes 0, 3 and 20 km x sun zeniths 0, 45, 75, 88 deg x view
// zeniths 0, 60, 85, 120 deg x azimuths 0, 150 deg (96); twilight, 10 m and 5 km x suns 90, 92,
// 95 deg x views 80, 88, 90, 92 deg x azimuths 0, 180 deg (48). Errors: the largest over the
// channels, relative to max(reference, 1e-4 x the noon zenith total radiance).
std::vector<reference::Geometry> multiple_scattering_sun_up_set();
std::vector<reference::Geometry> multiple_scattering_twilight_set();

// Runs it (options: bake_runs, opencl_device, progress). Throws GeneratorError.
MultipleScatteringBench run_multiple_scattering_bench(const atmosphere::Atmosphere& atmosphere,
                                                      const SweepOptions& options, long paths);

std::string multiple_scattering_json(const MultipleScatteringBench& bench);
std::string multiple_scattering_markdown(const MultipleScatteringBench& bench);
std::string replace_multiple_scattering_section(const std::string& document, const std::string& section);

}  // namespace skylut::bench
