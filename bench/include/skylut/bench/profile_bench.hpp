// The scene-profile benchmark behind `skylut bench --profiles` (docs/benchmarks.md "Scene
// profiles"): for every built-in profile with tables, its bake time (OpenCL), table bytes, GPU
// cost per pixel (Vulkan timestamps) and error against the reference inside its domain, each
// next to the full table's on the same 10,000 geometries of that domain.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "skylut/bench/bench_suite.hpp"

namespace skylut::bench {

struct ProfileRow {
  std::string profile;              // built-in name
  std::string domain;               // "altitudes [0, 2000] m, sun zeniths [0, 90] deg"
  std::string components;           // "rayleigh,mie", "rayleigh", ...
  std::string sizes;                // "T 512x128, S 8x80x36x13" ("" for an absent table)
  bool scattering = true;           // false: transmittance only (no sky cost or sky error)
  double bake_kernel_s = 0, bake_wall_s = 0;          // best of bake_runs, in-memory bakes
  std::uint64_t table_bytes = 0, full_table_bytes = 0;  // texel data at the stored precision
  double ns_per_pixel = 0, full_ns_per_pixel = 0;       // median of the timing rounds
  // Inside the domain (sun zeniths capped at 120 deg), sky radiance against the components the
  // profile's tables hold; the full table against the same.
  ErrorStats sun_up, all_suns, transmittance;
  ErrorStats full_sun_up, full_all_suns, full_transmittance;
};

struct ProfileBench {
  RunInfo info;
  double full_bake_kernel_s = 0, full_bake_wall_s = 0;
  std::vector<ProfileRow> rows;
};

inline constexpr const char* kProfilesBeginMarker = "<!-- skylut bench profiles begin -->";
inline constexpr const char* kProfilesEndMarker = "<!-- skylut bench profiles end -->";

// Runs it (options: repetitions, bake_runs, opencl_device, tolerance, threads, progress; the
// configurations are not used). Throws GeneratorError, vulkan::VulkanUnavailable, ...
ProfileBench run_profile_bench(const atmosphere::Atmosphere& atmosphere, const SweepOptions& options);

std::string profiles_json(const ProfileBench& bench);      // DIR/profiles.json: info + rows
std::string profiles_csv(const ProfileBench& bench);       // DIR/profiles.csv
std::string profiles_markdown(const ProfileBench& bench);  // the generated section
// `document` with the text between the profile markers replaced (rules of
// replace_generated_section).
std::string replace_profiles_section(const std::string& document, const std::string& section);

}  // namespace skylut::bench
