// `skylut eval`: reference values as JSON lines (one object per geometry). The field names are
// a public contract (docs/cli.md); add fields, never rename.
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include <ostream>

#include <nlohmann/json.hpp>

#include "geometry_csv.hpp"
#include "lut_source.hpp"
#include "option_range.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/cli/progress_reporter.hpp"
#include "skylut/atmosphere/number_text.hpp"
#include "skylut/reference/multiple_scattering.hpp"

namespace skylut::cli {
namespace {

nlohmann::ordered_json rgb(const atmosphere::Rgb& v) { return {v[0], v[1], v[2]}; }

nlohmann::ordered_json to_json(const reference::Geometry& g, const reference::SkySample& s) {
  nlohmann::ordered_json j;
  j["altitude_m"] = g.altitude_m;
  j["view_zenith_deg"] = g.view_zenith_deg;
  j["sun_zenith_deg"] = g.sun_zenith_deg;
  j["azimuth_deg"] = g.azimuth_deg;
  j["hits_ground"] = s.hits_ground;
  j["transmittance"] = rgb(s.transmittance);
  j["rayleigh"] = rgb(s.rayleigh);
  j["mie"] = rgb(s.mie);
  j["radiance"] = rgb(s.radiance);
  j["error_estimate"] = s.error_estimate;
  j["misses_atmosphere"] = s.misses_atmosphere;
  j["altitude_clamped"] = s.altitude_clamped;
  j["converged"] = s.converged;
  j["evaluations"] = s.evaluations;
  return j;
}

// Largest relative difference over channels; a channel whose reference is 0 counts 0 if the
// table agrees and 1 (100 %) if it does not.
double max_rel_error(const atmosphere::Rgb& got, const atmosphere::Rgb& want) {
  double e = 0.0;
  for (int c = 0; c < 3; ++c) {
    if (want[c] != 0.0) e = std::max(e, std::abs(got[c] - want[c]) / std::abs(want[c]));
    else if (got[c] != 0.0) e = std::max(e, 1.0);
  }
  return e;
}

bool all_finite(const atmosphere::Rgb& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// A NaN or Inf would print as JSON null and count as zero error in max_rel_error (every
// comparison with NaN is false): refuse the whole run instead, naming the geometry.
void require_finite_values(const reference::Geometry& g, const reference::SkySample& ref,
                    const runtime_cpp::SampledSky* lut) {
  const bool finite = all_finite(ref.transmittance) && all_finite(ref.rayleigh) && all_finite(ref.mie) &&
                      all_finite(ref.radiance) &&
                      (!lut || (all_finite(lut->transmittance) && all_finite(lut->rayleigh) &&
                                all_finite(lut->mie) && all_finite(lut->radiance)));
  if (finite) return;
  throw std::runtime_error(
      std::string(lut ? "the tables or the reference" : "the reference") +
      " gave a NaN or Inf value at altitude_m " + atmosphere::number_text(g.altitude_m) + ", view_zenith_deg " +
      atmosphere::number_text(g.view_zenith_deg) + ", sun_zenith_deg " + atmosphere::number_text(g.sun_zenith_deg) +
      ", azimuth_deg " + atmosphere::number_text(g.azimuth_deg) + "; no output written");
}

// The Monte Carlo fields (docs/cli.md): orders >= 2 with their error, the total radiance, and
// each order's radiance with its standard error up to the last non-zero one.
void add_multiple_fields(nlohmann::ordered_json& j, const reference::SkySample& ref,
                         const reference::MultipleScatteringSample& m) {
  atmosphere::Rgb total{};
  for (int c = 0; c < 3; ++c) total[c] = ref.rayleigh[c] + ref.mie[c] + m.multiple.radiance[c];
  j["multiple"] = rgb(m.multiple.radiance);
  j["multiple_standard_error"] = rgb(m.multiple.standard_error);
  j["multiple_error_estimate"] = m.multiple_error_estimate;
  j["total_radiance"] = rgb(total);
  std::size_t last = 0;
  for (std::size_t k = 0; k < m.orders.size(); ++k)
    if (m.orders[k].radiance != atmosphere::Rgb{0, 0, 0}) last = k + 1;
  nlohmann::ordered_json orders = nlohmann::ordered_json::array(), errors = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < last; ++k) {
    orders.push_back(rgb(m.orders[k].radiance));
    errors.push_back(rgb(m.orders[k].standard_error));
  }
  j["order_radiance"] = std::move(orders);
  j["order_standard_error"] = std::move(errors);
  j["multiple_truncated_fraction"] = m.truncated_fraction;
  j["multiple_paths"] = m.paths;
}

// `total`: the reference's total radiance (single + multiple) when --multiple gave it.
void add_lut_fields(nlohmann::ordered_json& j, const reference::SkySample& ref, const runtime_cpp::SampledSky& s,
                    const runtime_cpp::CpuSampler& sampler, const std::optional<atmosphere::Rgb>& total) {
  if (sampler.has_transmittance()) {
    j["lut_transmittance"] = rgb(s.transmittance);
    j["lut_transmittance_rel_error"] = max_rel_error(s.transmittance, ref.transmittance);
  }
  if (sampler.has_scattering()) {
    j["lut_rayleigh"] = rgb(s.rayleigh);
    j["lut_mie"] = rgb(s.mie);
    // Single scattering, as `radiance` is; the multiple component apart (docs/cli.md, the table-sampled fields).
    atmosphere::Rgb single{};
    for (int c = 0; c < 3; ++c) single[c] = s.rayleigh[c] + s.mie[c];
    j["lut_radiance"] = rgb(single);
    // Against the components the table holds (a profile may leave one out, docs/profiles.md).
    const lut_formats::TableMetadata& m = *sampler.scattering_metadata();
    atmosphere::Rgb want{};
    for (int c = 0; c < 3; ++c) want[c] = (m.rayleigh ? ref.rayleigh[c] : 0.0) + (m.mie ? ref.mie[c] : 0.0);
    std::vector<std::string> notes;
    if (m.multiple) {
      j["lut_multiple"] = rgb(s.multiple);
      j["lut_total_radiance"] = rgb(s.radiance);
      if (total) {
        j["lut_total_rel_error"] = max_rel_error(s.radiance, *total);
        atmosphere::Rgb ref_multiple{};  // the reference's `multiple`: total - rayleigh - mie
        for (int c = 0; c < 3; ++c) ref_multiple[c] = (*total)[c] - ref.rayleigh[c] - ref.mie[c];
        j["lut_multiple_rel_error"] = max_rel_error(s.multiple, ref_multiple);
      } else {
        notes.push_back("table holds multiple scattering (" + m.multiple_scattering +
                        "): add --multiple for the reference's and lut_total_rel_error");
      }
    }
    j["lut_rel_error"] = max_rel_error(single, want);
    if (s.altitude_outside_domain)
      notes.push_back("altitude outside the table's domain [" + atmosphere::number_text(m.altitude_min_m) + ", " +
                      atmosphere::number_text(m.altitude_top_m()) + "] m: clamped");
    if (s.sun_outside_domain)
      notes.push_back("sun zenith outside the table's domain [" + atmosphere::number_text(m.sun_zenith_min_deg) +
                      ", " + atmosphere::number_text(m.sun_zenith_max_deg) + "] deg: clamped");
    if (s.shadow_exit_outside_domain)
      notes.push_back("the shadow's exit lies outside the table's domain: clamped");
    if (s.sun_below_table)
      notes.push_back("sun below skylut:mu_s_min (the top's horizon): camera in the planet's shadow, shadow-exit lookup");
    if (!m.rayleigh || !m.mie)
      notes.push_back(std::string("table holds ") + m.components() + " only: lut_rel_error against that component");
    if (!notes.empty()) {
      std::string text;
      for (const auto& n : notes) text += (text.empty() ? "" : "; ") + n;
      j["lut_note"] = text;
    }
  }
}

}  // namespace

std::optional<runtime_cpp::CpuSampler> load_lut_for(const std::filesystem::path& dir,
                                                    const atmosphere::Atmosphere& atmosphere) {
  if (dir.empty()) return std::nullopt;
  runtime_cpp::CpuSampler sampler = runtime_cpp::CpuSampler::load(dir);
  if (atmosphere::atmosphere_to_json(sampler.atmosphere()) != atmosphere::atmosphere_to_json(atmosphere))
    throw InputError(dir.string() + " was baked for another atmosphere than the "
                     "one given; drop --preset/--atmosphere to use the tables' own");
  return sampler;
}

atmosphere::Atmosphere eval_atmosphere(const EvalOptions& options) {
  if (options.lut_dir.empty() || !options.atmosphere.preset.empty() ||
      !options.atmosphere.file.empty())
    return load_atmosphere(options.atmosphere);
  const auto m = lut_formats::read_manifest(options.lut_dir);
  return atmosphere::parse_atmosphere_json(m.atmosphere_json, (options.lut_dir / lut_formats::kManifestFile).string());
}

void run_eval(const EvalOptions& options, std::ostream& out, std::ostream& err) {
  // With --lut and no atmosphere flag, the tables' own atmosphere is the one evaluated.
  const atmosphere::Atmosphere atmosphere = eval_atmosphere(options);
  const std::optional<runtime_cpp::CpuSampler> sampler = load_lut_for(options.lut_dir, atmosphere);
  std::vector<reference::Geometry> geometries;
  std::size_t total = 1;  // geometries to evaluate
  if (!options.input_csv.empty()) {
    if (options.geometry) throw InputError("give either --input or the geometry flags, not both");
    // Every row is validated first (a bad row leaves stdout empty), holding none of them.
    total = count_geometry_csv_rows(options.input_csv);
  } else if (options.geometry) {
    require_geometry(*options.geometry, {"--altitude", "--view-zenith", "--sun-zenith", "--azimuth"});
    try {
      reference::validate_geometry(*options.geometry);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
    geometries.push_back(*options.geometry);
  } else {
    throw InputError("no geometry given: use --altitude, --view-zenith, --sun-zenith, "
                     "--azimuth, or --input FILE.csv");
  }
  require_in("--tolerance", options.tolerance, kMinTolerance, kMaxTolerance);
  require_in("--threads", options.threads, 0, reference::max_batch_threads());
  reference::ReferenceOptions ref_options;
  ref_options.tolerance = options.tolerance;
  std::unique_ptr<reference::ReferenceIntegrator> integrator;
  try {
    integrator = std::make_unique<reference::ReferenceIntegrator>(atmosphere, ref_options);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--") + e.what());
  }

  std::optional<reference::MultipleScatteringTracer> tracer;
  if (options.multiple) {
    reference::MultipleScatteringOptions mo;
    mo.paths = options.paths;
    mo.target_relative_error = options.target_error;
    mo.max_paths = std::max(options.max_paths, options.paths);
    mo.seed = options.seed;
    mo.max_order = options.max_order;
    mo.threads = options.threads;
    if (options.paths < 1) throw InputError("--paths = " + std::to_string(options.paths) + " is out of range; allowed: >= 1");
    try {
      tracer.emplace(atmosphere, mo);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--") + e.what());
    }
  }

  ProgressReporter reporter(err, "eval: ", !options.quiet && (total > 1 || options.multiple));
  std::size_t done_before = 0;  // geometries of the chunks already written
  std::function<void(std::size_t, std::size_t)> progress;
  if (reporter.enabled())
    progress = [&](std::size_t done, std::size_t) { reporter.items(done_before + done, total, "geometries"); };
  // Evaluated and written chunk by chunk (kChunkRows geometries, about 1 MB of JSON lines):
  // memory stays that of one chunk however many rows the CSV holds, and output starts early.
  constexpr std::size_t kChunkRows = 4096;
  std::optional<GeometryCsvReader> csv;
  if (!options.input_csv.empty()) csv.emplace(options.input_csv);
  std::string text;
  while (csv ? csv->next(geometries, kChunkRows) : !geometries.empty()) {
    const auto samples = reference::evaluate_batch(*integrator, geometries, options.threads, progress);
    text.clear();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      auto j = to_json(geometries[i], samples[i]);
      const reference::Geometry& g = geometries[i];
      std::optional<atmosphere::Rgb> total_radiance;
      if (tracer) {
        const reference::MultipleScatteringSample m = tracer->evaluate(g);
        add_multiple_fields(j, samples[i], m);
        total_radiance = atmosphere::Rgb{};
        for (int c = 0; c < 3; ++c)
          (*total_radiance)[c] = samples[i].rayleigh[c] + samples[i].mie[c] + m.multiple.radiance[c];
        if (reporter.enabled()) reporter.items(done_before + i + 1, total, "geometries (multiple scattering)");
      }
      if (sampler) {
        const runtime_cpp::SampledSky lut =
            sampler->sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
        require_finite_values(g, samples[i], &lut);
        add_lut_fields(j, samples[i], lut, *sampler, total_radiance);
      } else {
        require_finite_values(g, samples[i], nullptr);
      }
      text += j.dump();
      text += '\n';
    }
    out << text << std::flush;
    done_before += geometries.size();
    if (!csv) geometries.clear();
  }
  reporter.finish();
}

void run_presets(std::ostream& out) {
  for (const auto& name : atmosphere::preset_names()) out << name << '\n';
}

void run_preset(const std::string& name, std::ostream& out) {
  const std::string& text = atmosphere::preset_json(name);
  out << text;
  if (!text.empty() && text.back() != '\n') out << '\n';
}

}  // namespace skylut::cli
