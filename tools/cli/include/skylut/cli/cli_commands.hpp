// The library behind the `skylut` command line. main.cpp only parses arguments into these
// option structs and calls one function per subcommand; everything a command does lives here
// so tests and other tools can call it directly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/scene_profiles/scene_profile.hpp"

namespace skylut::cli {

// Bad user input (file, field, value, allowed range in the message); exit code kExitInvalidInput.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;       // the work itself failed
inline constexpr int kExitInvalidInput = 2;  // an argument, file or field was rejected
inline constexpr int kExitAccuracy = 4;      // bake --max-error: the verified error is too large

// Where the atmosphere comes from: exactly one of the two.
struct AtmosphereSource {
  std::string preset;                  // --preset NAME
  std::filesystem::path file;          // --atmosphere FILE
};
atmosphere::Atmosphere load_atmosphere(const AtmosphereSource& source);

// Reads a geometry CSV with the header `altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg`
// (extra whitespace and a trailing newline allowed; '#' comment lines skipped). Every row is
// validated before anything is returned; errors name the file, line, column and value.
std::vector<reference::Geometry> read_geometry_csv(const std::filesystem::path& path);

struct EvalOptions {
  AtmosphereSource atmosphere;
  std::optional<reference::Geometry> geometry;    // single geometry from flags, or
  std::filesystem::path input_csv;     // many from --input
  double tolerance = 1e-6;
  unsigned threads = 0;                // 0: all cores
  bool quiet = false;                  // no progress on stderr
  std::filesystem::path lut_dir;       // --lut DIR: add the table-sampled values (lut_*)
  // --multiple: add the Monte Carlo multiple-scattering reference (multiple, total_radiance, ...)
  bool multiple = false;
  long paths = 100000;                 // --paths: per colour channel (the starting count with --target-error)
  double target_error = 0.0;           // --target-error: relative standard error of `multiple` to reach (0: off)
  long max_paths = 100000000;          // --max-paths: the cap for --target-error
  std::uint64_t seed = 1;              // --seed
  int max_order = 64;                  // --max-order
};
// Writes one JSON object per line per geometry to `out`, progress to `err`. Nothing is
// written to `out` unless every input is valid and every geometry was evaluated.
void run_eval(const EvalOptions& options, std::ostream& out, std::ostream& err);
// The atmosphere eval uses: the flags, or with --lut alone the tables' own.
atmosphere::Atmosphere eval_atmosphere(const EvalOptions& options);

// `skylut irradiance` (docs/cli.md): the sky's irradiance on one surface from the reference's
// converged quadrature (reference::sky_irradiance), and with --lut the tables' (the CPU
// sampler's sky_irradiance): one JSON object on `out`.
struct IrradianceOptions {
  AtmosphereSource atmosphere;
  std::filesystem::path lut_dir;       // --lut DIR: add the lut_* fields
  double altitude_m = 0.0;
  double sun_zenith_deg = 0.0;
  double normal_zenith_deg = 0.0;      // 0: facing up
  double normal_azimuth_deg = 0.0;     // from the sun's
  double tolerance = 1e-4;             // between two refinements of the reference's rule
  unsigned threads = 0;
  bool quiet = false;                  // no progress on stderr
  // --multiple: add the Monte Carlo multiple scattering at the runtime's rule (surfaces that see
  // only the sky), `paths` per channel at each node
  bool multiple = false;
  long paths = 1024;
  std::uint64_t seed = 1;
};
void run_irradiance(const IrradianceOptions& options, std::ostream& out, std::ostream& err);

struct GeometrySetOptions {
  AtmosphereSource atmosphere;         // supplies the radius (horizon) and the thickness
  std::size_t count = 10000;
  double max_sun_zenith_deg = 120.0;
  std::uint64_t seed = 20261213;
  std::string focus = "uniform";       // --focus uniform|twilight|horizon
};
// Writes a fixed accuracy geometry set (skylut::reference::focus_geometry_set; uniform is
// accuracy_geometry_set) as an eval CSV.
void run_geometry_set(const GeometrySetOptions& options, std::ostream& out);

struct BakeCommand {
  AtmosphereSource atmosphere;
  std::filesystem::path out_dir;
  std::string tables;                               // --tables ("": the profile's)
  std::string profile = "full";                     // --profile NAME|FILE (docs/profiles.md)
  std::optional<double> altitude_m;                 // --altitude: one fixed camera altitude
  std::string altitude_range;                       // --altitude-range MIN,MAX (m)
  std::optional<double> sun_zenith_deg;             // --sun-zenith: one fixed sun
  std::string sun_zenith_range;                     // --sun-zenith-range MIN,MAX (deg)
  std::string components;                           // --components rayleigh,mie ("": the profile's)
  bool camera_inside = false;                       // --camera-inside: never above the top
  std::string size_transmittance;                   // --size-transmittance MUxR
  std::string size_scattering;                      // --size-scattering RxMUxMU_SxNU
  std::optional<int> samples;                       // --samples (absent: default)
  std::optional<int> transmittance_samples;         // --transmittance-samples
  std::optional<double> max_sun_zenith_deg;         // --max-sun-zenith
  bool half = false;                                // --half: half-float scattering
  bool no_compression = false;
  std::string compression = "none";                 // --compression none|zip|zips
  std::string device;
  bool json = false;                                // timing summary as JSON on stdout
  bool quiet = false;
  bool wait = false;                                // --wait: wait for another bake of --out
  std::optional<std::string> max_bytes;             // --max-bytes N[K|M|G] (absent: half the RAM)
  std::size_t verify = 2000;                        // --verify N: geometries checked (0: none)
  std::uint64_t verify_seed = 20261218;             // --verify-seed
  std::optional<double> max_error_pct;              // --max-error PCT: exit 4 above this p99
  std::optional<double> error_budget_pct;           // --error-budget PCT: the smallest sizes meeting it
  std::string multiple_scattering = "none";         // --multiple-scattering orders|approx|none
  std::optional<int> max_orders;                    // --max-orders N (orders only)
  std::optional<double> orders_tolerance_pct;       // --orders-tolerance PCT (orders only), per cent
};
// The bake's verification exceeded --max-error: nothing was written (exit kExitAccuracy).
class AccuracyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
void run_bake(const BakeCommand& command, std::ostream& out, std::ostream& err);
void run_list_devices(std::ostream& out);
// The profile a bake command asks for: --profile with the flags that change it applied.
scene_profiles::SceneProfile bake_profile(const BakeCommand& command);
void run_profiles(std::ostream& out);                          // `skylut profiles`
void run_profile(const std::string& name, std::ostream& out);  // `skylut profile NAME|FILE`

void run_info(const std::filesystem::path& path, bool json, std::ostream& out);
// `skylut info DIR --params`: the parameter block by GLSL member name and its std140 bytes in
// base64, as the engine-table loader computes them; refuses a manifest whose params disagree.
void run_info_params(const std::filesystem::path& dir, bool json, std::ostream& out);
// `skylut export DIR --format raw|exr-rgb --out OUT [--half]` (docs/cli.md "export").
struct ExportCommand {
  std::filesystem::path dir, out;
  std::string format;
  bool half = false, json = false, quiet = false, wait = false;
};
// Prints one line per written file (or, with json, the list as JSON) on `out`; progress on `err`.
void run_export(const ExportCommand& command, std::ostream& out, std::ostream& err);
// Prints "DIR: valid ..." and returns normally, or throws lut_formats::LutError with the reason.
void run_check(const std::filesystem::path& dir, std::ostream& out);

struct AccuracyCommand {
  std::filesystem::path lut_dir;
  std::size_t count = 10000;
  double tolerance = 1e-8;   // of the reference: far below the tables' error
  unsigned threads = 0;
  bool json = false;
  bool quiet = false;
  std::size_t worst = 0;     // --worst: list this many worst geometries per statistic
  // The geometry set's domain, "MIN,MAX": default the scattering table's (suns capped at 120
  // deg), e.g. to measure the full table inside a profile's domain.
  std::string altitude_range;  // --altitude-range, m
  std::string sun_zenith_range;  // --sun-zenith-range, deg
  std::string focus = "uniform";  // --focus uniform|twilight|horizon: the geometry set
};
void run_accuracy(const AccuracyCommand& command, std::ostream& out, std::ostream& err);

// `skylut render` (docs/cli.md): options as given; run_render validates all of them first.
struct RenderOptions {
  AtmosphereSource atmosphere;               // --preset / --atmosphere, or
  std::filesystem::path lut_dir;             // --lut DIR: exactly one of the three
  std::filesystem::path out;                 // --out FILE.png | FILE.exr
  int width = 0, height = 0;                 // --width, --height, pixels
  std::string projection;                    // --projection perspective | fisheye
  std::optional<double> camera_altitude_m;   // --camera-altitude, m
  std::optional<double> view_zenith_deg;     // default: 90 perspective, 0 fisheye
  std::optional<double> view_azimuth_deg;    // default 0
  std::optional<double> fov_deg;             // default: 90 perspective, 180 fisheye
  std::optional<double> sun_zenith_deg;      // --sun-zenith
  double sun_azimuth_deg = 0.0;              // --sun-azimuth
  std::string method = "lut";                // --method lut | raymarch | skyview
  std::optional<int> skyview_refinement;     // --skyview-refinement N (skyview only; 2)
  std::optional<std::string> filtering;      // --filtering hardware | manual (lut only)
  std::optional<std::string> steps;          // --steps VIEWxLIGHT (raymarch only; 16x8)
  double exposure_ev = 0.0;                  // --exposure, EV (PNG only)
  std::string channel = "all";               // --channel r | g | b | all
  bool no_sun_disc = false;                  // --no-sun-disc
  // --ground-albedo R,G,B | atmosphere: light the ground with the sun and the sky (absent: the
  // ground shows only the air in front of it, as before)
  std::optional<std::string> ground_albedo;
  bool compare = false;                      // --compare: reference + error images
  double tolerance = 1e-4;                   // --tolerance of the reference (--compare)
  unsigned threads = 0;                      // --threads of the reference, 0: all cores
  int repeat = 1;                            // --repeat: timed dispatches (median)
  bool json = false;                         // --json summary on stdout
  bool quiet = false;                        // --quiet: no progress on stderr
};
void run_render(const RenderOptions& options, std::ostream& out, std::ostream& err);

// `skylut bench` (docs/cli.md, docs/benchmarks.md): the sweep of table sizes, quadrature
// nodes, ray-march steps and runtime methods; bake time, bytes, GPU cost and error per
// configuration. run_bench validates every option before any work.
struct BenchOptions {
  AtmosphereSource atmosphere;          // default: --preset earth
  std::filesystem::path out_dir;        // --out DIR: results.json, results.csv, summary.json, ...
  bool quick = false;                   // --quick: the small subset, fewer repetitions
  std::string configs;                  // --configs ID,ID,...: only these (of the full sweep)
  bool list = false;                    // --list: print the configurations and exit
  std::optional<int> repetitions;       // --repetitions: timing rounds (default 9, quick 3)
  std::optional<int> bake_runs;         // --bake-runs: bakes per table (default 3, quick 1)
  std::string device;                   // --device: OpenCL device (as `skylut bake`)
  double tolerance = 1e-8;              // --tolerance of the reference
  unsigned threads = 0;                 // --threads of the reference, 0: all cores
  bool no_cache = false;                // --no-cache: neither read nor write DIR/reference-*.cache
  std::filesystem::path plot_dir;       // --plot-dir: where the SVG plots go (default --out)
  std::filesystem::path docs;           // --docs FILE: rewrite its generated section
  bool json = false;                    // --json: the summary on stdout
  bool quiet = false;                   // --quiet: no progress on stderr
  bool profiles = false;                // --profiles: the scene-profile benchmark instead
  bool frames = false;                  // --frames: the whole-frame benchmark instead (frames.json)
  bool multiple_scattering = false;     // --multiple-scattering: the methods' benchmark instead
  long paths = 16384;                   // --paths: its Monte Carlo paths per channel and geometry
};
void run_bench(const BenchOptions& options, std::ostream& out, std::ostream& err);

void run_presets(std::ostream& out);                          // one name per line
void run_preset(const std::string& name, std::ostream& out);  // the preset's JSON

}  // namespace skylut::cli
