// `skylut accuracy --lut DIR`: the tables' error against the reference over the fixed
// geometry set, in the three statistics docs/accuracy.md reports.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <tuple>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "option_range.hpp"
#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/float_inputs.hpp"
#include "skylut/accuracy/relative_error.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut/accuracy/statistics_json.hpp"
#include "skylut/accuracy/table_verification.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/atmosphere/number_text.hpp"
#include "skylut/scene_profiles/option_text.hpp"
#include "skylut/cli/progress_reporter.hpp"

namespace skylut::cli {
namespace {

// Thrown after the report is printed when some sampled or reference value was NaN or Inf, or
// when the reference missed its tolerance:
// main turns it into "skylut: failed: ..." and exit 1 (kExitFailure, docs/cli.md).
class NonFiniteValues : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

bool finite(const atmosphere::Rgb& v) {
  return accuracy::is_finite(v[0]) && accuracy::is_finite(v[1]) && accuracy::is_finite(v[2]);
}

}  // namespace

void run_accuracy(const AccuracyCommand& c, std::ostream& out, std::ostream& err) {
  const runtime_cpp::CpuSampler sampler = runtime_cpp::CpuSampler::load(c.lut_dir);
  const atmosphere::Atmosphere& atm = sampler.atmosphere();
  std::optional<reference::ReferenceIntegrator> maybe_ref;
  try {
    maybe_ref.emplace(atm, reference::ReferenceOptions{c.tolerance});
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--") + e.what());
  }
  const reference::ReferenceIntegrator& ref = *maybe_ref;
  if (c.count == 0) throw InputError("--count = 0; allowed: >= 1");
  require_in("--threads", c.threads, 0, reference::max_batch_threads());
  // The domain: the scattering table's (a scene profile's ranges), suns at most 120 deg, or
  // the ranges given.
  const accuracy::SampledDomain dom = accuracy::sampled_domain(sampler);
  double h0 = dom.altitude_min_m, h1 = dom.altitude_max_m, s0 = dom.sun_zenith_min_deg, s1 = dom.sun_zenith_max_deg;
  auto range = [](const std::string& flag, const std::string& text, double& lo, double& hi, double top,
                  const char* unit) {
    if (text.empty()) return;
    try {
      std::tie(lo, hi) = scene_profiles::parse_range(flag, text, "0,2000");
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
    if (!(lo >= 0.0 && hi <= top)) reject_value(flag, text, "must lie within [0, " + atmosphere::number_text(top) + "] " + unit);
  };
  range("--altitude-range", c.altitude_range, h0, h1, atm.thickness_m(), "m");
  range("--sun-zenith-range", c.sun_zenith_range, s0, s1, 180.0, "deg");
  const std::optional<reference::GeometryFocus> focus = reference::parse_geometry_focus(c.focus);
  if (!focus) reject_value("--focus", c.focus, "allowed: uniform, twilight, horizon");
  const auto set = reference::focus_geometry_set(*focus, atm.bottom_radius_m, h0, h1, s0, s1, c.count);
  // Radiance against the components the table holds (a profile may leave one out).
  const bool with_rayleigh = !sampler.scattering_metadata() || sampler.scattering_metadata()->rayleigh;
  const bool with_mie = !sampler.scattering_metadata() || sampler.scattering_metadata()->mie;
  auto held = [&](const reference::SkySample& r, int ch) {
    return (with_rayleigh ? r.rayleigh[ch] : 0.0) + (with_mie ? r.mie[ch] : 0.0);
  };
  ProgressReporter reporter(err, "accuracy: ", !c.quiet);
  std::function<void(std::size_t, std::size_t)> progress;
  if (!c.quiet)
    progress = [&reporter](std::size_t done, std::size_t total) { reporter.items(done, total, "reference"); };
  const auto refs = reference::evaluate_batch(ref, set, c.threads, progress);
  reporter.finish();
  const reference::SkySample noon = ref.evaluate(reference::Geometry{0.0, 0.0, 0.0, 0.0});  // the floor: full sky

  // The transmittance of the geometry the sampler actually sees (accuracy::float_input_geometries),
  // the reference evaluated there. Its difference from the end-to-end statistic is what
  // rounding the inputs alone costs.
  const std::vector<reference::Geometry> float_set = accuracy::float_input_geometries(set);
  const auto float_refs = sampler.has_transmittance() ? reference::evaluate_batch(ref, float_set, c.threads)
                                                      : std::vector<reference::SkySample>{};
  // Radiance against the components the table holds, the floor from the full noon sky.
  accuracy::SkyErrorSplits sky(noon.radiance);
  accuracy::ErrorAccumulator transmittance_float;
  std::vector<runtime_cpp::SampledSky> samples(set.size());
  double ref_error = 0.0;
  std::size_t non_finite = 0;  // geometries with a NaN or Inf among the values compared
  std::optional<std::size_t> first_non_finite;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const reference::Geometry& g = set[i];
    const reference::SkySample& r = refs[i];
    ref_error = std::max(ref_error, r.error_estimate);
    auto s = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    // Single scattering, what the reference computes: a table's multiple component is left out
    // (its error against the full sky: skylut bench --multiple-scattering).
    for (int ch = 0; ch < 3; ++ch) s.radiance[ch] = s.rayleigh[ch] + s.mie[ch];
    samples[i] = s;
    bool finite_here = true;
    if (sampler.has_transmittance()) {
      sky.add_transmittance(g, i, s.transmittance, r.transmittance);
      transmittance_float.add(accuracy::transmittance_error(s.transmittance, float_refs[i].transmittance), g, i);
      finite_here = finite_here && finite(s.transmittance) && finite(r.transmittance) &&
                    finite(float_refs[i].transmittance);
    }
    if (sampler.has_scattering()) {
      const atmosphere::Rgb want{held(r, 0), held(r, 1), held(r, 2)};
      sky.add_radiance(g, i, s.radiance, want);
      finite_here = finite_here && finite(s.radiance) && finite(want);
    }
    if (!finite_here) {
      ++non_finite;
      if (!first_non_finite) first_non_finite = i;
    }
  }
  const accuracy::ErrorStatistics transmittance = sky.transmittance().statistics();
  const accuracy::ErrorStatistics transmittance_at_float = transmittance_float.statistics();
  const accuracy::ErrorStatistics day = sky.sun_up().statistics();
  const accuracy::ErrorStatistics all = sky.all_suns().statistics();
  const accuracy::ErrorStatistics twilight = sky.twilight().statistics();

  nlohmann::ordered_json j;
  j["lut"] = c.lut_dir.string();
  j["geometries"] = set.size();
  j["focus"] = reference::to_string(*focus);
  j["domain"] = {{"altitude_m", {h0, h1}}, {"sun_zenith_deg", {s0, s1}}};
  j["reference_tolerance"] = c.tolerance;
  j["reference_max_error_estimate"] = ref_error;
  if (sampler.has_transmittance()) {
    j["transmittance"] = accuracy::statistics_json(transmittance);
    j["transmittance_at_float_inputs"] = accuracy::statistics_json(transmittance_at_float);
  }
  if (sampler.has_scattering()) {
    j["radiance_sun_above_horizon"] = accuracy::statistics_json(day);
    j["radiance_all_suns_floor_1e-4_noon"] = accuracy::statistics_json(all);
    j["radiance_twilight_sun_zenith_85_100_floor_1e-4_noon"] = accuracy::statistics_json(twilight);
  }
  j["non_finite"] = non_finite;
  // A reference that missed its tolerance is no yardstick: every figure above is suspect.
  std::size_t not_converged = 0;
  for (const auto& r : refs) not_converged += r.converged ? 0 : 1;
  for (const auto& r : float_refs) not_converged += r.converged ? 0 : 1;
  j["reference_not_converged"] = not_converged;
  // After the report (stdout complete, JSON or text): the command fails when any value was
  // NaN or Inf, naming the first such geometry.
  auto fail_if_non_finite = [&] {
    if (!first_non_finite) return;
    const reference::Geometry& g = set[*first_non_finite];
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%zu of %zu geometries have a NaN or Inf sampled or reference value (counted as infinite "
                  "errors), the first geometry %zu (%.1f m, view zenith %.4f deg, sun zenith %.2f deg, azimuth "
                  "%.1f deg)",
                  non_finite, set.size(), *first_non_finite, g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg,
                  g.azimuth_deg);
    throw NonFiniteValues(c.lut_dir.string() + ": " + buf);
  };
  auto fail_if_not_converged = [&] {
    if (not_converged == 0) return;
    throw NonFiniteValues(c.lut_dir.string() + ": the reference did not converge to --tolerance " +
                          atmosphere::number_text(c.tolerance) + " for " + std::to_string(not_converged) + " of " +
                          std::to_string(refs.size() + float_refs.size()) +
                          " evaluations (converged: false), so the errors above are not measured against it");
  };
  if (c.json) {
    out << j.dump(2) << '\n';
    fail_if_non_finite();
    fail_if_not_converged();
    return;
  }
  auto line = [&](const char* name, const accuracy::ErrorStatistics& s) {
    char buf[320];
    const reference::Geometry& g = s.max_at;
    std::snprintf(buf, sizeof buf, "%-40s n=%-6zu median %.3e  p99 %.3e  max %.3e at (%.1f m, %.4f, %.2f, %.1f)",
                  name, s.count, s.median, s.p99, s.max, g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg,
                  g.azimuth_deg);
    out << buf;
    if (s.non_finite > 0) out << "  non-finite " << s.non_finite;
    out << '\n';
  };
  out << "relative error of " << c.lut_dir.string() << " against the reference (tolerance "
      << c.tolerance << ", largest estimate " << ref_error << "), " << set.size() << " geometries (" << reference::to_string(*focus) << " set), altitudes ["
      << h0 << ", " << h1 << "] m, sun zeniths [" << s0 << ", " << s1 << "] deg:\n";
  if (sampler.has_transmittance()) {
    line("transmittance", transmittance);
    line("transmittance, reference at float inputs", transmittance_at_float);
  }
  if (sampler.has_scattering()) {
    line("radiance, sun above the horizon", day);
    line("radiance, all suns, floor 1e-4 x noon", all);
    line("radiance, twilight (sun 85-100 deg), floor", twilight);
  }
  // --worst N: the geometries behind each maximum, with the sampled and reference values
  // in the channel with the largest error.
  auto worst = [&](const char* name, const accuracy::ErrorAccumulator& stat, bool radiance) {
    if (c.worst == 0) return;
    const std::vector<accuracy::RankedError> ranked = stat.worst(c.worst);
    out << "worst " << ranked.size() << ", " << name
        << ": error  altitude_m  view_zenith  sun_zenith  azimuth  sampled  reference  channel\n";
    for (const accuracy::RankedError& worst_one : ranked) {
      const std::size_t i = worst_one.index;
      const reference::Geometry& g = set[i];
      int ch = 0;  // the channel with the largest error
      double e_ch = -1.0;
      for (int k3 = 0; k3 < 3; ++k3) {
        const double e_k = radiance ? accuracy::relative_error(samples[i].radiance[k3], held(refs[i], k3), sky.floor()[k3])
                                    : accuracy::relative_error(samples[i].transmittance[k3], refs[i].transmittance[k3], 0.0);
        if (e_k > e_ch) {
          e_ch = e_k;
          ch = k3;
        }
      }
      const double got = radiance ? samples[i].radiance[ch] : samples[i].transmittance[ch];
      const double want = radiance ? held(refs[i], ch) : refs[i].transmittance[ch];
      char buf[256];
      std::snprintf(buf, sizeof buf, "  %.3e  %9.1f  %9.4f  %7.3f  %6.1f  %.4e  %.4e  %d\n", worst_one.error,
                    g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg, got, want, ch);
      out << buf;
    }
  };
  if (sampler.has_transmittance()) worst("transmittance", sky.transmittance(), false);
  if (sampler.has_scattering()) worst("radiance, all suns", sky.all_suns(), true);
  if (not_converged > 0) out << "reference not converged: " << not_converged << " evaluations\n";
  fail_if_non_finite();
  fail_if_not_converged();
}

}  // namespace skylut::cli
