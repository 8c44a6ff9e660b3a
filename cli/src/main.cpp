// skylut command line: argument parsing only; each subcommand calls one library function in
// skylut::cli (cli/include/skylut/cli_commands.hpp).
#include <iostream>

#include <CLI/CLI.hpp>

#include "skylut/cli_commands.hpp"
#include "skylut/version.hpp"

namespace {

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
  skylut::Geometry geometry;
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

  GeometrySetOptions set_options;
  auto* set_cmd = app.add_subcommand(
      "geometry-set",
      "Print the fixed accuracy geometry set as a CSV for `eval --input` (altitudes 0..top, "
      "30 % of view directions within 1 deg of the horizon)");
  add_atmosphere_options(*set_cmd, set_options.atmosphere);
  set_cmd->add_option("--count", set_options.count, "Number of geometries")->default_val(10000);
  set_cmd->add_option("--max-sun-zenith", set_options.max_sun_zenith_deg,
                      "Largest sun zenith angle, deg")
      ->default_val(120.0);
  set_cmd->add_option("--seed", set_options.seed, "Seed of the deterministic sequence")
      ->default_val(20261213);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*presets_cmd) run_presets(std::cout);
    if (*preset_cmd) run_preset(preset_name, std::cout);
    if (*set_cmd) run_geometry_set(set_options, std::cout);
    if (*eval_cmd) {
      if (alt->count() > 0) eval.geometry = geometry;
      run_eval(eval, std::cout, std::cerr);
    }
  } catch (const InputError& e) {
    std::cerr << "skylut: error: " << e.what() << '\n';
    return kExitInvalidInput;
  } catch (const skylut::AtmosphereError& e) {
    std::cerr << "skylut: error: " << e.what() << '\n';
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "skylut: failed: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}
