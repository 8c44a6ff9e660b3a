// The benchmark sweep behind `skylut bench` (docs/cli.md, docs/benchmarks.md): table sizes
// per axis, the generator's quadrature nodes, float against half, the GLSL ray-march's step
// counts and the three runtime methods, each measured for bake time (OpenCL), table bytes,
// GPU cost per pixel (Vulkan timestamps) and error against the double reference over the
// fixed 10,000-geometry accuracy set; then the analysis (Pareto front, dominance, growth
// fits, knees) and the reports (JSON, CSV, SVG plots, the Markdown section of
// docs/benchmarks.md). The sweep needs the devices; everything after it is pure functions of
// the results, so tests exercise it without any device.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::bench {

// --- configurations ----------------------------------------------------------------------

struct Config {
  std::string id;          // what --configs names: "default", "s-mu-160", "rm-16x8", ...
  std::string family;      // the sweep it belongs to (kFamily* below)
  std::string label;       // words for the tables of docs/benchmarks.md
  bool tables = true;      // false: the GLSL ray-march (no tables)
  generator::BakeOptions bake;        // tables: sizes, quadrature nodes, precision
  double texel_factor = 1; // scattering-scale family: nominal scattering texels / default's
  bool manual = true;      // tables: also measure the manual-filtering method
  int view_steps = 0, light_steps = 0;  // ray-march
  bool quick = false;      // part of the --quick subset
};

inline constexpr const char* kFamilyDefault = "default";
inline constexpr const char* kFamilyTransmittance = "transmittance-axis";  // one axis halved/doubled
inline constexpr const char* kFamilyScatteringAxis = "scattering-axis";    // one axis halved/doubled
inline constexpr const char* kFamilyScatteringScale = "scattering-scale";  // all four axes together
inline constexpr const char* kFamilySamples = "samples";                   // scattering nodes per ray
inline constexpr const char* kFamilyTransmittanceSamples = "transmittance-samples";
inline constexpr const char* kFamilyPrecision = "precision";               // half floats
inline constexpr const char* kFamilyRaymarch = "raymarch";

// Every configuration of the full sweep, in the order it runs (the default first).
const std::vector<Config>& all_configs();
// The --quick subset (Config::quick), same order.
std::vector<Config> quick_configs();
// The configurations named by `ids` (comma-separated, from all_configs()), in sweep order;
// throws std::invalid_argument naming the unknown id and listing the known ones.
std::vector<Config> select_configs(const std::string& ids);

// --- results -------------------------------------------------------------------------------

// count, median, p99, max (rank min(n - 1, floor(q n)) of the sorted errors), max_at and
// non_finite (geometries with a NaN or Inf value, each an infinite error): skylut::accuracy's.
using ErrorStats = accuracy::ErrorStatistics;

// Sky radiance (sun up, all suns with the floor) and transmittance errors of `values` (the
// runtime's radiance and transmittance per geometry) against `reference`, by the rules of
// docs/accuracy.md (skylut/accuracy/splits.hpp): max over channels; sun up: sun zenith <= 90
// deg and some channel lit; all suns: relative to max(reference, 1e-4 x noon); a NaN or Inf
// counts as an infinite error.
// transmittance_at_float: the same transmittance against the reference evaluated at the
// float32-rounded altitude and view cosine the runtime received (the float32 contract,
// docs/accuracy.md "Float32 transmittance at grazing rays"); empty without those references.
struct SkyErrors {
  ErrorStats sun_up, all_suns, transmittance, transmittance_at_float;
};
struct RuntimeValue {
  std::array<double, 3> radiance{}, transmittance{};
};
SkyErrors sky_errors(const std::vector<reference::Geometry>& set, const std::vector<reference::SkySample>& reference,
                     const reference::SkySample& noon, const std::vector<RuntimeValue>& values,
                     const std::vector<atmosphere::Rgb>* transmittance_at_float = nullptr);
// "" when every value was finite, else what marks the row in the progress line and the
// Markdown table: "NaN or Inf in 3 radiance and 1 transmittance values (infinite errors)",
// counting geometries (all suns: every geometry's radiance).
std::string non_finite_note(const SkyErrors& errors);

struct Result {
  std::string method;  // "lut", "lut-manual", "raymarch"
  Config config;
  // Bake (tables only; 0 for the ray-march): best of bake_runs in-memory bakes (the first in
  // the configuration's turn, the others spread over the timing rounds).
  int bake_runs = 0;
  double bake_kernel_s = 0, bake_transmittance_kernel_s = 0, bake_scattering_kernel_s = 0;
  double bake_wall_s = 0;
  std::uint64_t transmittance_texels = 0, scattering_texels = 0;
  std::uint64_t table_bytes = 0;  // texel data at the stored precision (3 channels T, 6 S)
  std::uint64_t gpu_bytes = 0;    // what this runtime uploads (RGBA32F textures)
  // GPU cost: median over `dispatches` rounds (each the second of two back-to-back
  // timestamped dispatches of rays_per_dispatch rays), and the fastest and slowest round.
  double ns_per_pixel = 0, ns_per_pixel_min = 0, ns_per_pixel_max = 0;
  std::size_t rays_per_dispatch = 0;
  int dispatches = 0;
  std::string cost_clock = "gpu-timestamps";  // or "host-wall" where the queue has none
  SkyErrors errors;           // on the fixed set
  SkyErrors twilight_errors;  // on the twilight set (geometry-set --focus twilight)
  std::string key() const { return method + " " + config.id; }
};

struct RunInfo {
  bool quick = false;
  bool selection = false;       // --configs: a chosen subset
  std::string command;          // the command line that produced the results (canonical)
  std::string date_utc;         // "2026-12-14 10:31 UTC"
  std::string atmosphere;       // the atmosphere's name
  std::string opencl_device;    // "" when no configuration needed tables
  std::string vulkan_device, vulkan_driver;
  int repetitions = 0;          // timing rounds (each times every row once)
  int bake_runs = 0;
  std::size_t geometries = 0;
  std::size_t twilight_geometries = 0;  // the twilight set's
  double reference_tolerance = 0, reference_max_error_estimate = 0, reference_s = 0;
  bool reference_from_cache = false;
  std::size_t sun_up_geometries = 0;
  double wall_s = 0;            // the whole sweep
  double load_start = -1, load_end = -1;  // 1-minute load average at start and end (-1 unknown)

  std::string version;          // skylut version
};

struct SweepOptions {
  std::vector<Config> configs;
  int repetitions = 5;              // timing rounds
  int bake_runs = 1;
  std::string opencl_device;        // BakeOptions::device
  double tolerance = 1e-8;          // of the reference
  unsigned threads = 0;             // of the reference, 0: all cores
  std::filesystem::path cache_dir;  // reference cache directory; empty: no cache
  std::function<void(const std::string&)> progress;  // one line, no newline
};

struct Sweep {
  RunInfo info;
  std::vector<Result> results;
};

// The sets of the sweep: the fixed set accuracy_geometry_set(R, H, kGeometries) (default sun
// range and seed), and the twilight set focus_geometry_set(twilight, R, 0, H, 0, 180,
// kGeometries), on which every row's errors are measured too (its cost only on the fixed set).
inline constexpr std::size_t kGeometries = 10000;

// Runs every configuration (throws GeneratorError, vulkan::VulkanUnavailable, ...). The reference
// is computed once per set (or read from cache_dir, keyed by a hash of the atmosphere, the geometries,
// the tolerance and the skylut version).
Sweep run_sweep(const atmosphere::Atmosphere& atmosphere, const SweepOptions& options);

// --- analysis (pure) -----------------------------------------------------------------------

// Is a ray-march setting dominated by a table setting: lower sun-up p99 at lower cost.
struct Dominance {
  std::string raymarch;     // config id
  double raymarch_ns = 0, raymarch_p99 = 0;
  bool dominated = false;
  std::string by;           // Result::key() of the dominating table row (the default's if it
                            // dominates, else the one with the lowest p99 among those that do)
  double by_ns = 0, by_p99 = 0;
  // Not dominated: the cheapest table row and the most accurate one, for the counterexample.
  std::string cheapest_table, best_table;
};

// How a bake time y grows: y = c * (texels x samples)^e (one exponent) and
// y = c * texels^a * samples^b (two, where both vary), least squares in log space over one
// point per table configuration; and y / (texels x samples) in ns per texel and node.
struct GrowthFit {
  std::size_t points = 0;                 // table configurations
  std::optional<double> exponent_work;    // e; absent without two distinct texels x samples
  double r2_work = 0;                     // of the one-exponent fit, log space
  std::optional<double> exponent_texels;  // a
  std::optional<double> exponent_samples; // b
  double r2 = 0;                          // of the two-exponent fit (when both vary)
  double ns_per_unit_min = 0, ns_per_unit_median = 0, ns_per_unit_max = 0;
  // y = fixed_s + ns_per_unit * 1e-9 * texels x samples, least squares in linear space.
  std::optional<double> fixed_s, ns_per_unit;
  double r2_affine = 0;
};

// The knee of a decreasing error curve (error against cost, both on log axes): the point
// farthest below the chord from its cheapest to its dearest point (Kneedle), or none when no
// point lies at least kKneeThreshold below it (straight or growing returns in log-log). Both
// coordinates are normalised to [0, 1] in log space, the chord runs from (0, 1) to (1, 0).
inline constexpr double kKneeThreshold = 0.1;
struct Knee {
  std::vector<std::string> curve;  // Result::key() of the points, cheapest first
  std::vector<double> x, y;
  bool found = false;
  std::size_t index = 0;           // into curve
  double distance = 0;             // below the chord, normalised log units
  std::optional<double> slope;     // d log y / d log x, least squares over the curve
};

struct Analysis {
  std::optional<std::size_t> default_row;  // the default tables with hardware filtering
  std::vector<std::string> pareto;         // keys on the front of (ns_per_pixel, p99), cheapest first
  std::vector<Dominance> dominance;        // one per ray-march row
  bool all_raymarch_dominated = false;     // and at least one ray-march row
  GrowthFit scattering_kernel, transmittance_kernel, bake_wall;
  // table_bytes == 12 x transmittance texels + (24 float | 12 half) x scattering texels for
  // every table row: the only way the bytes grow.
  bool bytes_linear = false;
  std::size_t table_rows = 0;
  Knee size_knee;      // scattering-scale family (+ default): p99 against table_bytes
  Knee samples_knee;   // samples family (+ default): p99 against the bake kernel time
  Knee raymarch_knee;  // ray-march rows: p99 against ns_per_pixel
  Knee front_knee;     // the Pareto front: p99 against ns_per_pixel
};

Analysis analyse(const std::vector<Result>& results);

// --- reports (pure) ------------------------------------------------------------------------

inline constexpr const char* kBeginMarker = "<!-- skylut bench begin -->";
inline constexpr const char* kEndMarker = "<!-- skylut bench end -->";

// results.json: a JSON array, one object per row (fields: docs/cli.md "skylut bench").
std::string results_json(const std::vector<Result>& results, const Analysis& analysis);
// results.csv: the same rows, scalar fields, a header line.
std::string results_csv(const std::vector<Result>& results, const Analysis& analysis);
// summary.json (and `--json` on stdout): the run, the analysis, the files written.
std::string summary_json(const RunInfo& info, const std::vector<Result>& results, const Analysis& analysis,
                         const std::vector<std::filesystem::path>& files);
// SVG plots: sun-up p99 against ns per pixel (log axes, every row, the Pareto front drawn,
// front/ray-march/default points labelled), and p99 against table MiB for the table rows.
std::string pareto_svg(const std::vector<Result>& results, const Analysis& analysis, const RunInfo& info);
std::string table_sizes_svg(const std::vector<Result>& results, const Analysis& analysis, const RunInfo& info);
// Where the document that holds the section finds the run's files (relative links).
struct ReportLinks {
  std::string pareto_svg = "bench_pareto.svg", sizes_svg = "bench_table_sizes.svg";
  std::string results_json = "results.json", results_csv = "results.csv", summary_json = "summary.json";
};
// The generated Markdown section (without the markers).
std::string markdown_section(const RunInfo& info, const std::vector<Result>& results, const Analysis& analysis,
                             const ReportLinks& links);
// `document` with the text between the kBeginMarker and kEndMarker lines replaced by
// `section`; throws std::invalid_argument unless each marker occurs exactly once, begin first.
std::string replace_generated_section(const std::string& document, const std::string& section);
// The same for any pair of marker lines.
std::string replace_section_between(const std::string& document, const std::string& section,
                                    const std::string& begin, const std::string& end);

// The current time as RunInfo::date_utc writes it: "2026-12-14 10:31 UTC".
std::string utc_now();

}  // namespace skylut::bench
