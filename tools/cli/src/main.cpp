// skylut command line: argument parsing only; each subcommand calls one library function in
// skylut::cli (tools/cli/include/skylut/cli/cli_commands.hpp).
#include <cstdint>
#include <iostream>

#include <CLI/CLI.hpp>

#include "skylut/cli/cli_commands.hpp"
#include "skylut/generator/generator.hpp"
#include "usage_error.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/version.hpp"
#ifdef SKYLUT_HAVE_VIEWER
#include "skylut/viewer/viewer.hpp"
#endif

namespace {

// Largest --count of a geometry set: 10^7 geometries are 320 MB as doubles (four per
// geometry) before any sample is computed, 1000 times the default count.
constexpr std::int64_t kMaxGeometryCount = 10'000'000;

void add_atmosphere_options(CLI::App& cmd, skylut::cli::AtmosphereSource& source) {
  auto* preset = cmd.add_option("--preset", source.preset,
                                "Embedded atmosphere preset (see `skylut presets`)");
  auto* file = cmd.add_option("--atmosphere", source.file,
                              "Atmosphere JSON file (docs/atmosphere_format.md)");
  preset->excludes(file);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace skylut::cli;
  CLI::App app{"skylut: physically based sky lookup tables and their double-precision "
               "reference.\nDocs: docs/README.md"};
  app.set_version_flag("--version", std::string("skylut ") + skylut::kVersion);
  app.require_subcommand(1);

  auto* presets_cmd = app.add_subcommand("presets", "List the embedded atmosphere presets");

  std::string preset_name;
  auto* preset_cmd = app.add_subcommand(
      "preset", "Print an embedded preset's atmosphere JSON (usable with --atmosphere)");
  preset_cmd->add_option("name", preset_name, "Preset name")->required();

  EvalOptions eval;
  skylut::reference::Geometry geometry;
  auto* eval_cmd = app.add_subcommand(
      "eval", "Evaluate the reference integral: one JSON line per geometry on stdout");
  add_atmosphere_options(*eval_cmd, eval.atmosphere);
  auto* alt = eval_cmd->add_option("--altitude", geometry.altitude_m,
                                   "Camera altitude above the ground, m (< 0 is clamped to 0)");
  auto* vz = eval_cmd->add_option("--view-zenith", geometry.view_zenith_deg,
                                  "View zenith angle, deg, [0, 180]");
  auto* sz = eval_cmd->add_option("--sun-zenith", geometry.sun_zenith_deg,
                                  "Sun zenith angle, deg, [0, 180]");
  auto* az = eval_cmd->add_option("--azimuth", geometry.azimuth_deg,
                                  "View azimuth minus sun azimuth, deg, [-360, 360]");
  auto* input = eval_cmd->add_option(
      "--input", eval.input_csv,
      "CSV of geometries with header altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg");
  for (auto* o : {alt, vz, sz, az}) {
    o->excludes(input);
    for (auto* other : {alt, vz, sz, az})
      if (other != o) o->needs(other);
  }
  eval_cmd->add_option("--tolerance", eval.tolerance,
                       "Requested relative error of every value, [1e-12, 0.1]")
      ->default_val(1e-6);
  eval_cmd->add_option("--threads", eval.threads, "Worker threads (0: all cores)")
      ->default_val(0);
  eval_cmd->add_flag("--quiet,-q", eval.quiet, "No progress on stderr");
  eval_cmd->add_flag("--multiple", eval.multiple,
                     "Add multiple scattering (Monte Carlo reference): multiple, multiple_error_estimate, "
                     "total_radiance, each order's radiance and standard error");
  eval_cmd->add_option("--paths", eval.paths, "--multiple: paths per colour channel (the start with --target-error)")
      ->default_val(100000)
      ->check(CLI::Range(1L, 1000000000L));
  eval_cmd->add_option("--target-error", eval.target_error,
                       "--multiple: double the paths until the standard error of `multiple` is at most this "
                       "fraction of it in every channel, [0, 1) (0: off)")
      ->default_val(0.0)
      ->check(CLI::Range(0.0, 0.999999));
  eval_cmd->add_option("--max-paths", eval.max_paths, "--multiple --target-error: most paths per channel")
      ->default_val(100000000)
      ->check(CLI::Range(1L, 10000000000L));
  eval_cmd->add_option("--seed", eval.seed, "--multiple: seed of the random sequence (same seed, same result)")
      ->default_val(1);
  eval_cmd->add_option("--max-order", eval.max_order, "--multiple: highest scattering order counted, [2, 1000]")
      ->default_val(64)
      ->check(CLI::Range(2, 1000));
  eval_cmd->add_option("--lut", eval.lut_dir,
                       "Baked directory: add the table-sampled lut_* fields (without --preset or "
                       "--atmosphere, the tables' own atmosphere is used)");

  IrradianceOptions irradiance;
  auto* irradiance_cmd = app.add_subcommand(
      "irradiance", "The sky's irradiance on a surface (reference, and --lut the tables'): one JSON object");
  add_atmosphere_options(*irradiance_cmd, irradiance.atmosphere);
  irradiance_cmd->add_option("--altitude", irradiance.altitude_m, "Surface altitude above the ground, m")
      ->default_val(0.0);
  irradiance_cmd->add_option("--sun-zenith", irradiance.sun_zenith_deg, "Sun zenith angle, deg, [0, 180]")
      ->required();
  irradiance_cmd->add_option("--normal-zenith", irradiance.normal_zenith_deg,
                             "Zenith angle of the surface's normal, deg, [0, 180] (0: facing up)")
      ->default_val(0.0);
  irradiance_cmd->add_option("--normal-azimuth", irradiance.normal_azimuth_deg,
                             "Azimuth of the normal minus the sun's, deg, [-360, 360]")
      ->default_val(0.0);
  irradiance_cmd->add_option("--tolerance", irradiance.tolerance,
                             "Relative change between two refinements of the reference's rule that ends them, "
                             "[1e-8, 0.1]")
      ->default_val(1e-4);
  irradiance_cmd->add_option("--threads", irradiance.threads, "Worker threads (0: all cores)")->default_val(0);
  irradiance_cmd->add_flag("--quiet,-q", irradiance.quiet, "No progress on stderr");
  irradiance_cmd->add_flag("--multiple", irradiance.multiple,
                           "Add multiple scattering (Monte Carlo reference at the runtime's nodes; surfaces that "
                           "see only the sky): multiple_sky_irradiance, its standard error, total_sky_irradiance");
  irradiance_cmd->add_option("--paths", irradiance.paths, "--multiple: paths per colour channel at each node")
      ->default_val(1024)
      ->check(CLI::Range(1L, 100000000L));
  irradiance_cmd->add_option("--seed", irradiance.seed, "--multiple: seed of the first node (node i: seed + i)")
      ->default_val(1);
  irradiance_cmd->add_option("--lut", irradiance.lut_dir,
                             "Baked directory: add the table-sampled lut_* fields (without --preset or "
                             "--atmosphere, the tables' own atmosphere is used)");

  GeometrySetOptions set_options;
  auto* set_cmd = app.add_subcommand(
      "geometry-set",
      "Print the fixed accuracy geometry set as a CSV for `eval --input` (altitudes 0..top, "
      "30 % of view directions within 1 deg of the horizon)");
  add_atmosphere_options(*set_cmd, set_options.atmosphere);
  set_cmd->add_option("--count", set_options.count, "Number of geometries, 1..10000000")
      ->default_val(10000)
      ->check(whole_number_in(1, kMaxGeometryCount));
  set_cmd->add_option("--max-sun-zenith", set_options.max_sun_zenith_deg,
                      "Largest sun zenith angle, deg")
      ->default_val(120.0);
  set_cmd->add_option("--seed", set_options.seed, "Seed of the deterministic sequence")
      ->default_val(20261213);
  set_cmd->add_option("--focus", set_options.focus,
                      "Where the set concentrates: uniform (the fixed set), twilight (suns 85-100 deg, "
                      "views near the horizon, 0-20 km), horizon (views near the horizon)")
      ->default_val("uniform");

  BakeCommand bake;
  auto* bake_cmd = app.add_subcommand(
      "bake", "Bake transmittance and single-scattering tables (OpenEXR) with OpenCL");
  add_atmosphere_options(*bake_cmd, bake.atmosphere);
  bake_cmd->add_option("--out", bake.out_dir, "Output directory (created if needed)")->required();
  bake_cmd->add_option("--profile", bake.profile,
                       "Scene profile: a built-in name (see `skylut profiles`) or a profile JSON file "
                       "(docs/profiles.md); the flags below change it")
      ->default_val("full");
  bake_cmd->add_option("--tables", bake.tables,
                       "Comma-separated tables to bake: transmittance, scattering (default: the profile's)");
  auto* bake_alt = bake_cmd->add_option("--altitude", bake.altitude_m,
                                        "One fixed camera altitude, m: a 3D scattering table");
  bake_cmd->add_option("--altitude-range", bake.altitude_range,
                       "Camera altitudes MIN,MAX in m covered by the scattering table")
      ->excludes(bake_alt);
  auto* bake_sun = bake_cmd->add_option("--sun-zenith", bake.sun_zenith_deg,
                                        "One fixed sun zenith angle, deg (with --altitude: a 2D sky table)");
  bake_cmd->add_option("--sun-zenith-range", bake.sun_zenith_range,
                       "Sun zenith angles MIN,MAX in deg covered by the scattering table")
      ->excludes(bake_sun);
  bake_cmd->add_option("--components", bake.components,
                       "Scattering components to bake: rayleigh, mie (default: the profile's)");
  bake_cmd->add_flag("--camera-inside", bake.camera_inside,
                     "The camera never leaves the atmosphere (the runtime drops the view-from-space path)");
  bake_cmd->add_option("--size-transmittance", bake.size_transmittance,
                       "Transmittance table size MUxR (default 512x128; MU even)");
  bake_cmd->add_option("--size-scattering", bake.size_scattering,
                       "Scattering table size RxMUxMU_SxNU (default 40x112x40x10; MU even)");
  bake_cmd->add_option("--samples", bake.samples,
                       "Quadrature nodes per view ray for scattering, multiple of 8 (default 16)");
  bake_cmd->add_option("--transmittance-samples", bake.transmittance_samples,
                       "Quadrature nodes per ray for transmittance, multiple of 8 (default 64)");
  bake_cmd->add_option("--max-sun-zenith", bake.max_sun_zenith_deg,
                       "Deprecated, no effect since table mapping 2 (each altitude's sun axis runs from its own "
                       "horizon to the zenith); accepted, with a warning, for old scripts");
  bake_cmd->add_flag("--half", bake.half, "Store the scattering table as half floats");
  bake_cmd->add_flag("--no-compression", bake.no_compression, "Same as --compression none");
  bake_cmd->add_option("--compression", bake.compression, "EXR compression: none (default), zip or zips (docs/benchmarks.md)")->check(CLI::IsMember({"none", "zip", "zips"}));
  bake_cmd->add_option("--device", bake.device,
                       "OpenCL device: index or name substring (see `skylut devices`)");
  bake_cmd->add_option("--multiple-scattering", bake.multiple_scattering,
                       "Multiple scattering, written to scattering_multiple.exr: approx (Hillaire 2020), orders "
                       "(iterated orders, Bruneton 2017) or none (single scattering, the default)")
      ->default_val("none");
  bake_cmd->add_option("--max-orders", bake.max_orders,
                       "--multiple-scattering orders: the highest order computed, 2..64 (default 16); the bake "
                       "warns when the orders had not converged by it");
  bake_cmd->add_option("--orders-tolerance", bake.orders_tolerance_pct,
                       "--multiple-scattering orders: stop once an order adds less than PCT per cent of any cell's "
                       "radiance or changes its estimate with the orders above it (a geometric series) by less, "
                       "1e-7..10 (default 0.1)");
  bake_cmd->add_flag("--json", bake.json, "Print the timings as JSON on stdout");
  bake_cmd->add_flag("--quiet,-q", bake.quiet, "No progress on stderr");
  bake_cmd->add_flag("--wait", bake.wait, "Wait for another bake of the same --out to finish (default: fail naming it)");
  bake_cmd->add_option("--max-bytes", bake.max_bytes,
                       "Refuse a bake whose memory estimate exceeds N bytes (suffix K, M, G: binary; default half the RAM)");
  bake_cmd->add_option("--verify", bake.verify,
                       "Geometries checked against the reference after the bake, half near sunset and the horizon "
                       "(the manifest's verification; 0 skips)")
      ->default_val(2000)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  bake_cmd->add_option("--verify-seed", bake.verify_seed, "Seed of the verification's geometries")
      ->default_val(20261218);
  bake_cmd->add_option("--max-error", bake.max_error_pct,
                       "Fail (exit 4, nothing written or replaced) when the verified radiance p99 exceeds PCT per cent")
      ->check(CLI::PositiveNumber);
  bake_cmd->add_option("--error-budget", bake.error_budget_pct,
                       "Bake the smallest tables whose verified radiance p99 is at most PCT per cent (candidates "
                       "scaled from the profile's sizes, within --max-bytes; exit 4 when none meets it)")
      ->check(CLI::PositiveNumber);

  auto* profiles_cmd = app.add_subcommand("profiles", "List the built-in scene profiles (docs/profiles.md)");
  std::string profile_name;
  auto* profile_cmd = app.add_subcommand(
      "profile", "Print a scene profile's JSON (a built-in name or a file; usable with bake --profile)");
  profile_cmd->add_option("name", profile_name, "Built-in profile name or profile JSON file")->required();

  auto* devices_cmd = app.add_subcommand("devices", "List the OpenCL devices `bake --device` accepts");

  std::filesystem::path info_path;
  bool info_json = false;
  auto* info_cmd = app.add_subcommand("info", "Print a table's or a baked directory's metadata");
  info_cmd->add_option("path", info_path, "A .exr table or a baked directory")->required();
  info_cmd->add_flag("--json", info_json, "Machine-readable JSON");
  bool info_params = false;
  info_cmd->add_flag("--params", info_params,
                     "Print the parameter block (every SkylutParams member by its GLSL name, and its std140 bytes "
                     "in base64) of a baked directory");

  ExportCommand export_options;
  auto* export_cmd = app.add_subcommand(
      "export", "Write a baked directory's tables for engines without skylut's C++: raw .bin textures as the "
                "runtime uploads them, or plain R, G, B EXR files; OUT/skylut.json lists sizes, formats, params, "
                "hashes (docs/cli.md)");
  export_cmd->add_option("dir", export_options.dir, "Baked directory")->required();
  export_cmd->add_option("--format", export_options.format, "raw | exr-rgb")->required();
  export_cmd->add_option("--out", export_options.out, "Output directory, replaced as a whole (atomically)")->required();
  export_cmd->add_flag("--half", export_options.half,
                       "raw: float16 textures instead of float32; exr-rgb: HALF scattering files");
  export_cmd->add_flag("--json", export_options.json, "Print the written files as JSON");
  export_cmd->add_flag("-q,--quiet", export_options.quiet, "No progress on stderr");
  export_cmd->add_flag("--wait", export_options.wait, "Wait for another export or bake of OUT instead of failing");

  std::filesystem::path check_dir;
  auto* check_cmd = app.add_subcommand(
      "check", "Validate a baked directory (exit 0 valid, 2 with the reason)");
  check_cmd->add_option("dir", check_dir, "Baked directory")->required();

  AccuracyCommand accuracy;
  auto* accuracy_cmd = app.add_subcommand(
      "accuracy", "Measure a baked directory's error against the reference over the fixed "
                  "geometry set (docs/accuracy.md)");
  accuracy_cmd->add_option("--lut", accuracy.lut_dir, "Baked directory")->required();
  accuracy_cmd->add_option("--count", accuracy.count, "Geometries, 1..10000000")
      ->default_val(10000)
      ->check(whole_number_in(1, kMaxGeometryCount));
  accuracy_cmd->add_option("--tolerance", accuracy.tolerance, "Reference tolerance")
      ->default_val(1e-8);
  accuracy_cmd->add_option("--threads", accuracy.threads, "Worker threads (0: all cores)")
      ->default_val(0);
  accuracy_cmd->add_flag("--json", accuracy.json, "Machine-readable JSON");
  accuracy_cmd->add_option("--altitude-range", accuracy.altitude_range,
                           "Altitudes MIN,MAX of the geometry set, m (default: the scattering table's domain)");
  accuracy_cmd->add_option("--sun-zenith-range", accuracy.sun_zenith_range,
                           "Sun zeniths MIN,MAX of the geometry set, deg (default: the table's domain, at most 0,120)");
  accuracy_cmd->add_option("--focus", accuracy.focus,
                           "Geometry set: uniform (the fixed set), twilight or horizon (see geometry-set)")
      ->default_val("uniform");
  accuracy_cmd->add_flag("--quiet,-q", accuracy.quiet, "No progress on stderr");
  accuracy_cmd->add_option("--worst", accuracy.worst, "List the N worst geometries per statistic")
      ->default_val(0);

  RenderOptions render;
  auto* render_cmd = app.add_subcommand(
      "render", "Render a PNG/EXR of the sky through the GLSL runtime on Vulkan (tables or ray-march), "
                "optionally compared pixel by pixel with the reference (docs/cli.md)");
  add_atmosphere_options(*render_cmd, render.atmosphere);
  render_cmd->add_option("--lut", render.lut_dir, "Baked directory (instead of --preset/--atmosphere)")
      ->excludes("--preset")
      ->excludes("--atmosphere");
  render_cmd->add_option("--out", render.out, "Output image: FILE.png (tone-mapped sRGB) or FILE.exr (linear)")
      ->required();
  render_cmd->add_option("--width", render.width, "Image width, pixels, 1..8192")->required();
  render_cmd->add_option("--height", render.height, "Image height, pixels, 1..8192")->required();
  render_cmd->add_option("--projection", render.projection, "perspective | fisheye (equidistant)")->required();
  render_cmd->add_option("--camera-altitude", render.camera_altitude_m, "Camera altitude above the ground, m, [0, 1e9]")
      ->required();
  render_cmd->add_option("--view-zenith", render.view_zenith_deg,
                         "Zenith angle of the image centre, deg, [0, 180] (default 90 perspective, 0 fisheye)");
  render_cmd->add_option("--view-azimuth", render.view_azimuth_deg,
                         "Azimuth of the image centre, deg, [-360, 360], 0 = north, 90 = east (default 0)");
  render_cmd->add_option("--fov", render.fov_deg,
                         "Field of view, deg: horizontal, (0, 180) perspective (default 90); across the image "
                         "circle, (0, 360] fisheye (default 180)");
  render_cmd->add_option("--sun-zenith", render.sun_zenith_deg, "Sun zenith angle, deg, [0, 180]")->required();
  render_cmd->add_option("--sun-azimuth", render.sun_azimuth_deg, "Sun azimuth, deg, [-360, 360] (default 0)");
  render_cmd->add_option("--method", render.method,
                         "lut (the tables per pixel) | raymarch (no tables) | skyview (a per-frame sky-view "
                         "texture built from the tables, sampled per pixel)")->default_val("lut");
  render_cmd->add_option("--skyview-refinement", render.skyview_refinement,
                         "skyview: table intervals per sky-view interval, 1..16 (default 2)");
  render_cmd->add_option("--filtering", render.filtering,
                         "lut: hardware (texture filtering, default) | manual (texelFetch + mix, exact weights)");
  render_cmd->add_option("--steps", render.steps, "raymarch: VIEWxLIGHT steps per ray (default 16x8)");
  render_cmd->add_option("--exposure", render.exposure_ev, "PNG exposure, EV, [-64, 64] (default 0)")
      ->default_val(0.0);
  render_cmd->add_option("--channel", render.channel, "r | g | b: keep one channel, the others zero | all")
      ->default_val("all");
  render_cmd->add_flag("--no-sun-disc", render.no_sun_disc, "Leave the sun disc out");
  render_cmd->add_option("--ground-albedo", render.ground_albedo,
                         "Light the ground (a Lambertian surface of this albedo, R,G,B in [0, 1], or "
                         "`atmosphere` for its ground_albedo) with the sun and the sky");
  render_cmd->add_flag("--compare", render.compare,
                       "Also evaluate the reference per pixel: STEM_error.png/.exr next to --out, statistics");
  render_cmd->add_option("--tolerance", render.tolerance, "--compare: reference tolerance, [1e-12, 0.1]")
      ->default_val(1e-4);
  render_cmd->add_option("--threads", render.threads, "--compare: reference threads (0: all cores)")
      ->default_val(0);
  render_cmd->add_option("--repeat", render.repeat, "Timed GPU dispatches, 1..1000; the median is reported")
      ->default_val(1);
  render_cmd->add_flag("--json", render.json, "Print a JSON summary on stdout");
  render_cmd->add_flag("--quiet,-q", render.quiet, "No progress on stderr");

  BenchOptions bench;
  auto* bench_cmd = app.add_subcommand(
      "bench", "Sweep table sizes, quadrature nodes, ray-march steps and runtime methods: bake time, bytes, GPU "
               "cost per pixel and error against the reference; results.json/.csv, SVG plots (docs/cli.md)");
  add_atmosphere_options(*bench_cmd, bench.atmosphere);
  bench_cmd->add_option("--out", bench.out_dir,
                        "Output directory (created if needed): results.json, results.csv, summary.json, "
                        "benchmarks_section.md, the reference cache");
  bench_cmd->add_flag("--quick", bench.quick, "The small subset (under 3 minutes here), 3 timing rounds, 1 bake each");
  bench_cmd->add_option("--configs", bench.configs,
                        "Only these configurations of the full sweep, comma-separated ids (see --list)");
  bench_cmd->add_flag("--list", bench.list, "Print the configurations (id, family, description) and exit");
  bench_cmd->add_option("--repetitions", bench.repetitions,
                        "Timing rounds, each timing every configuration and method once; the median is reported, 1..100 "
                        "(default 9, --quick 3)");
  bench_cmd->add_option("--bake-runs", bench.bake_runs, "Bakes per table configuration, best kept, 1..10 (default 3, --quick 1)");
  bench_cmd->add_option("--device", bench.device, "OpenCL device: index or name substring (see `skylut devices`)");
  bench_cmd->add_option("--tolerance", bench.tolerance, "Reference tolerance, [1e-12, 0.1]")->default_val(1e-8);
  bench_cmd->add_option("--threads", bench.threads, "Reference worker threads (0: all cores)")->default_val(0);
  bench_cmd->add_flag("--no-cache", bench.no_cache, "Neither read nor write the reference cache in --out");
  bench_cmd->add_option("--plot-dir", bench.plot_dir,
                        "Directory of bench_pareto.svg and bench_table_sizes.svg (default: --out)");
  bench_cmd->add_option("--docs", bench.docs,
                        "Markdown file whose section between <!-- skylut bench begin --> and <!-- skylut bench end --> "
                        "is rewritten (e.g. docs/benchmarks.md); without it no document is touched");
  bench_cmd->add_flag("--json", bench.json, "Print the summary (summary.json) on stdout");
  bench_cmd->add_flag("--quiet,-q", bench.quiet, "No progress on stderr");
  bench_cmd->add_flag("--profiles", bench.profiles,
                      "The scene-profile benchmark instead of the sweep: each built-in profile's bake time, bytes, "
                      "GPU cost and error inside its domain against the full tables (DIR/profiles.json, "
                      "profiles.csv; --docs rewrites the section between <!-- skylut bench profiles begin/end -->)");
  bench_cmd->add_flag("--frames", bench.frames,
                      "The whole-frame benchmark instead of the sweep: the sky pass of 1280x720 and 1920x1080 frames "
                      "(noon, sunset, 10 km, space) with the sky-view texture, the per-pixel tables and the 16x8 "
                      "ray-march, GPU-timed, errors against the reference (writes frames.json, frames_run.json, "
                      "frames.md; --quick: one 320x180 size, two views)");
  bench_cmd->add_flag("--multiple-scattering", bench.multiple_scattering,
                      "The multiple-scattering benchmark instead of the sweep: bake kernel time of each method "
                      "(none, approx, orders) and its error against single + Monte Carlo multiple scattering on "
                      "sun-up and twilight geometries (DIR/multiple_scattering.json; --docs rewrites the section "
                      "between <!-- skylut bench multiple-scattering begin/end -->)");
  bench_cmd->add_option("--paths", bench.paths,
                        "--multiple-scattering: Monte Carlo paths per colour channel and geometry, 256..16777216 "
                        "(default 16384)");

#ifdef SKYLUT_HAVE_VIEWER
  skylut::viewer::ViewerOptions view;
  auto* view_cmd = app.add_subcommand(
      "view", "Interactive sky viewer (OpenGL 3.3 window, parameter panel, background re-bakes); headless "
              "with --frames/--script/--screenshot under Xvfb (docs/viewer.md)");
  auto* view_preset = view_cmd->add_option("--preset", view.preset, "Embedded atmosphere preset (default earth)");
  auto* view_file = view_cmd->add_option("--atmosphere", view.atmosphere, "Atmosphere JSON file");
  auto* view_lut = view_cmd->add_option("--lut", view.lut_dir, "Start with this baked directory's tables");
  view_preset->excludes(view_file)->excludes(view_lut);
  view_file->excludes(view_lut);
  view_cmd->add_option("--width", view.width, "Window width, pixels, 16..8192")->default_val(1280);
  view_cmd->add_option("--height", view.height, "Window height, pixels, 16..8192")->default_val(720);
  view_cmd->add_option("--frames", view.frames, "Exit after N frames (0: run until the window is closed)")
      ->default_val(0);
  view_cmd->add_option("--screenshot", view.screenshot, "PNG written after the last frame (needs --frames)");
  view_cmd->add_option("--script", view.script, "Timed events: parameter changes, keys, actions (docs/viewer.md)");
  view_cmd->add_option("--log", view.log_file, "Log file (default $XDG_STATE_HOME/skylut/view.log or "
                                               "~/.local/state/skylut/view.log)");
  view_cmd->add_option("--screenshot-dir", view.screenshot_dir, "Directory of F12/P screenshots")->default_val(".");
  view_cmd->add_option("--size-transmittance", view.size_transmittance, "Bake size MUxR (default 512x128)");
  view_cmd->add_option("--size-scattering", view.size_scattering, "Bake size RxMUxMU_SxNU (default 40x112x40x10)");
  view_cmd->add_option("--device", view.device, "OpenCL device: index or name substring (see `skylut devices`)");
  view_cmd->add_option("--profile", view.profile,
                       "Scene profile of the bakes: a built-in name (`skylut profiles`) or a profile file "
                       "(default: the --lut directory's, else full); the panel switches it");
  view_cmd->add_option("--sun-elevation", view.sun_elevation_deg, "Sun elevation at start, deg, [-90, 90]")
      ->default_val(10.0);
  view_cmd->add_option("--sun-azimuth", view.sun_azimuth_deg, "Sun azimuth at start, deg, [-360, 360]")
      ->default_val(0.0);
  view_cmd->add_option("--exposure", view.exposure_ev, "Exposure, EV, [-16, 16]")->default_val(0.0);
  view_cmd->add_option("--mode", view.mode, "lut | raymarch | error | skyview")->default_val("lut");
  view_cmd->add_flag("--no-ui", view.hide_ui, "Start with the panels hidden (F1 toggles)");
  bool view_no_vsync = false;
  view_cmd->add_flag("--no-vsync", view_no_vsync, "Swap without waiting for the display (frame-time measurements)");
#endif

  add_value_checks(app);  // empty values, non-decimal integers: refused for every option alike
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, e, argc, argv, std::cout, std::cerr);  // usage errors: exit 2
  }

#ifdef SKYLUT_HAVE_VIEWER
  if (*view_cmd) {
    view.vsync = !view_no_vsync;
    return skylut::viewer::run_viewer(view);  // prints its own errors; exit codes in viewer.hpp
  }
#endif
  try {
    if (*presets_cmd) run_presets(std::cout);
    if (*preset_cmd) run_preset(preset_name, std::cout);
    if (*set_cmd) run_geometry_set(set_options, std::cout);
    if (*bake_cmd) run_bake(bake, std::cout, std::cerr);
    if (*profiles_cmd) run_profiles(std::cout);
    if (*profile_cmd) run_profile(profile_name, std::cout);
    if (*devices_cmd) run_list_devices(std::cout);
    if (*info_cmd && info_params) run_info_params(info_path, info_json, std::cout);
    else if (*info_cmd) run_info(info_path, info_json, std::cout);
    if (*check_cmd) run_check(check_dir, std::cout);
    if (*export_cmd) run_export(export_options, std::cout, std::cerr);
    if (*accuracy_cmd) run_accuracy(accuracy, std::cout, std::cerr);
    if (*render_cmd) run_render(render, std::cout, std::cerr);
    if (*bench_cmd) run_bench(bench, std::cout, std::cerr);
    if (*irradiance_cmd) run_irradiance(irradiance, std::cout, std::cerr);
    if (*eval_cmd) {
      if (alt->count() > 0) eval.geometry = geometry;
      run_eval(eval, std::cout, std::cerr);
    }
  } catch (const InputError& e) {
    std::cerr << "skylut: error: " << e.what() << '\n';
    return kExitInvalidInput;
  } catch (const skylut::atmosphere::AtmosphereError& e) {
    std::cerr << "skylut: error: " << e.what() << '\n';
    return kExitInvalidInput;
  } catch (const skylut::lut_formats::LutError& e) {
    std::cerr << "skylut: error: " << e.what() << '\n';
    return kExitInvalidInput;
  } catch (const AccuracyError& e) {
    std::cerr << "skylut: error: " << e.what() << '\n';
    return kExitAccuracy;
  } catch (const skylut::generator::GeneratorError& e) {
    std::cerr << "skylut: OpenCL: " << e.what() << '\n';
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "skylut: failed: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}
