// `skylut irradiance`: the sky's irradiance on a surface as one JSON object. The field names are
// a public contract (docs/cli.md); add fields, never rename.
#include <cmath>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "lut_source.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/atmosphere/number_text.hpp"
#include "skylut/reference/sky_irradiance.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::cli {
namespace {

nlohmann::ordered_json rgb(const atmosphere::Rgb& v) { return {v[0], v[1], v[2]}; }

atmosphere::Rgb sum(const atmosphere::Rgb& a, const atmosphere::Rgb& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

void require_range(const char* option, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw InputError(std::string(option) + " = " + atmosphere::number_text(value) + " is out of range; allowed: " +
                     atmosphere::number_text(lo) + " to " + atmosphere::number_text(hi));
}

}  // namespace

void run_irradiance(const IrradianceOptions& options, std::ostream& out, std::ostream& err) {
  if (!std::isfinite(options.altitude_m))
    throw InputError("--altitude = " + atmosphere::number_text(options.altitude_m) + " is not a finite number");
  require_range("--sun-zenith", options.sun_zenith_deg, 0.0, 180.0);
  require_range("--normal-zenith", options.normal_zenith_deg, 0.0, 180.0);
  require_range("--normal-azimuth", options.normal_azimuth_deg, -360.0, 360.0);
  require_range("--tolerance", options.tolerance, 1e-8, 0.1);
  EvalOptions source;  // the atmosphere as `eval` resolves it (the tables' own with --lut alone)
  source.atmosphere = options.atmosphere;
  source.lut_dir = options.lut_dir;
  const atmosphere::Atmosphere atmosphere = eval_atmosphere(source);
  const std::optional<runtime_cpp::CpuSampler> sampler = load_lut_for(options.lut_dir, atmosphere);
  if (sampler) {
    if (!sampler->has_transmittance() || !sampler->has_scattering())
      throw InputError(options.lut_dir.string() + " holds no " +
                       (sampler->has_transmittance() ? "scattering" : "transmittance") +
                       " table; the irradiance needs both (bake with --tables transmittance,scattering)");
  }
  const reference::ReferenceIntegrator integrator(atmosphere, reference::ReferenceOptions{1e-6});
  const reference::SurfaceGeometry surface{options.altitude_m, options.sun_zenith_deg, options.normal_zenith_deg,
                                           options.normal_azimuth_deg};
  reference::SkyIrradianceOptions refine;
  refine.tolerance = options.tolerance;
  refine.threads = options.threads;
  if (!options.quiet)
    refine.on_rule = [&err](int zenith_nodes, int azimuth_nodes) {
      err << "skylut irradiance: reference rule " << zenith_nodes << " x " << azimuth_nodes << " nodes per piece\n";
    };
  const reference::SkyIrradiance ref = reference::sky_irradiance(integrator, surface, refine);
  nlohmann::ordered_json j;
  j["altitude_m"] = options.altitude_m;
  j["sun_zenith_deg"] = options.sun_zenith_deg;
  j["normal_zenith_deg"] = options.normal_zenith_deg;
  j["normal_azimuth_deg"] = options.normal_azimuth_deg;
  j["sky_irradiance"] = rgb(ref.irradiance);
  j["sun_irradiance"] = rgb(ref.sun_irradiance);
  j["surface_irradiance"] = rgb(sum(ref.irradiance, ref.sun_irradiance));
  j["error_estimate"] = ref.error_estimate;
  j["converged"] = ref.converged;
  j["zenith_nodes"] = ref.zenith_nodes;
  j["azimuth_nodes"] = ref.azimuth_nodes;
  std::optional<reference::MultipleSkyIrradiance> ms;
  if (options.multiple) {
    if (!options.quiet)
      err << "skylut irradiance: multiple scattering, " << options.paths << " paths per channel at each node\n";
    reference::MultipleScatteringOptions mo;
    mo.paths = options.paths;
    mo.seed = options.seed;
    mo.threads = options.threads;
    try {
      ms = reference::multiple_sky_irradiance(atmosphere, surface, mo, SKYLUT_IRRADIANCE_ZENITH_NODES,
                                              SKYLUT_IRRADIANCE_AZIMUTH_NODES);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--multiple: ") + e.what());
    }
    j["multiple_sky_irradiance"] = rgb(ms->irradiance);
    j["multiple_standard_error"] = rgb(ms->standard_error);
    j["total_sky_irradiance"] = rgb(sum(ref.irradiance, ms->irradiance));
    j["multiple_paths_per_node"] = ms->paths_per_node;
    j["multiple_nodes"] = ms->nodes;
  }
  if (sampler) {
    const atmosphere::Rgb sky = sampler->sky_irradiance(options.altitude_m, options.sun_zenith_deg,
                                                        options.normal_zenith_deg, options.normal_azimuth_deg);
    const atmosphere::Rgb sun = sampler->sun_irradiance(options.altitude_m, options.sun_zenith_deg,
                                                        options.normal_zenith_deg, options.normal_azimuth_deg);
    double e = 0.0;
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(sky[c]) || !std::isfinite(sun[c]))
        throw std::runtime_error("the tables gave a NaN or Inf irradiance; no output written");
      if (ref.irradiance[c] != 0.0) e = std::max(e, std::abs(sky[c] - ref.irradiance[c]) / ref.irradiance[c]);
      else if (sky[c] != 0.0) e = std::max(e, 1.0);
    }
    j["lut_sky_irradiance"] = rgb(sky);
    j["lut_sun_irradiance"] = rgb(sun);
    j["lut_surface_irradiance"] = rgb(sum(sky, sun));
    j["lut_rel_error"] = e;
    j["lut_multiple_scattering"] = sampler->scattering_metadata()->multiple_scattering;
    if (ms) {
      const atmosphere::Rgb total = sum(ref.irradiance, ms->irradiance);
      double et = 0.0;
      for (int c = 0; c < 3; ++c) et = std::max(et, std::abs(sky[c] - total[c]) / total[c]);
      j["lut_total_rel_error"] = et;
    }
  }
  out << j.dump() << '\n';
}

}  // namespace skylut::cli
