// `skylut accuracy --lut DIR`: the tables' error against the reference over the fixed
// geometry set, in the three statistics docs/accuracy.md reports.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <tuple>
#include <ostream>

#include <nlohmann/json.hpp>

#include "option_range.hpp"
#include "skylut/cli_commands.hpp"
#include "skylut/cpu_sampler.hpp"
#include "skylut/geometry_set.hpp"
#include "skylut/number_text.hpp"
#include "skylut/option_text.hpp"
#include "skylut/progress_reporter.hpp"

namespace skylut::cli {
namespace {

struct Stat {
  std::vector<double> errors;
  std::vector<std::pair<double, std::size_t>> ranked;  // (error, geometry index), for --worst
  double max = -1.0;
  Geometry where{};
  void add(double e, const Geometry& g, std::size_t index) {
    errors.push_back(e);
    ranked.emplace_back(e, index);
    if (e > max) {
      max = e;
      where = g;
    }
  }
  double quantile(double q) {
    if (errors.empty()) return 0.0;
    const double n = static_cast<double>(errors.size());
    const auto k = static_cast<std::size_t>(std::min(n - 1.0, q * n));
    std::nth_element(errors.begin(), errors.begin() + k, errors.end());
    return errors[k];
  }
  nlohmann::ordered_json json() {
    nlohmann::ordered_json j;
    j["count"] = errors.size();
    j["median"] = quantile(0.5);
    j["p99"] = quantile(0.99);
    j["max"] = std::max(max, 0.0);
    j["max_at"] = {{"altitude_m", where.altitude_m}, {"view_zenith_deg", where.view_zenith_deg},
                   {"sun_zenith_deg", where.sun_zenith_deg}, {"azimuth_deg", where.azimuth_deg}};
    return j;
  }
};

double rel(double got, double want, double floor) {
  const double scale = std::max(std::abs(want), floor);
  if (scale == 0.0) return got == 0.0 ? 0.0 : 1.0;
  return std::abs(got - want) / scale;
}

}  // namespace

void run_accuracy(const AccuracyCommand& c, std::ostream& out, std::ostream& err) {
  const lut::CpuSampler sampler = lut::CpuSampler::load(c.lut_dir);
  const Atmosphere& atm = sampler.atmosphere();
  std::optional<ReferenceIntegrator> maybe_ref;
  try {
    maybe_ref.emplace(atm, ReferenceOptions{c.tolerance});
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--") + e.what());
  }
  const ReferenceIntegrator& ref = *maybe_ref;
  if (c.count == 0) throw InputError("--count = 0; allowed: >= 1");
  // The domain: the scattering table's (a scene profile's ranges), suns at most 120 deg, or
  // the ranges given.
  double h0 = 0.0, h1 = atm.thickness_m(), s0 = 0.0, s1 = 120.0;
  if (const lut::TableMetadata* m = sampler.scattering_metadata()) {
    h0 = m->altitude_min_m;
    h1 = m->altitude_top_m();
    s0 = m->sun_zenith_min_deg;
    s1 = std::min(m->sun_zenith_max_deg, 120.0);
    s0 = std::min(s0, s1);
  }
  auto range = [](const std::string& flag, const std::string& text, double& lo, double& hi, double top,
                  const char* unit) {
    if (text.empty()) return;
    try {
      std::tie(lo, hi) = parse_range(flag, text, "0,2000");
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
    if (!(lo >= 0.0 && hi <= top)) reject_value(flag, text, "must lie within [0, " + number_text(top) + "] " + unit);
  };
  range("--altitude-range", c.altitude_range, h0, h1, atm.thickness_m(), "m");
  range("--sun-zenith-range", c.sun_zenith_range, s0, s1, 180.0, "deg");
  const auto set = domain_geometry_set(atm.bottom_radius_m, h0, h1, s0, s1, c.count);
  // Radiance against the components the table holds (a profile may leave one out).
  const bool with_rayleigh = !sampler.scattering_metadata() || sampler.scattering_metadata()->rayleigh;
  const bool with_mie = !sampler.scattering_metadata() || sampler.scattering_metadata()->mie;
  auto held = [&](const SkySample& r, int ch) {
    return (with_rayleigh ? r.rayleigh[ch] : 0.0) + (with_mie ? r.mie[ch] : 0.0);
  };
  ProgressReporter reporter(err, "accuracy: ", !c.quiet);
  std::function<void(std::size_t, std::size_t)> progress;
  if (!c.quiet)
    progress = [&reporter](std::size_t done, std::size_t total) { reporter.items(done, total, "reference"); };
  const auto refs = evaluate_batch(ref, set, c.threads, progress);
  reporter.finish();
  const SkySample noon = ref.evaluate(Geometry{0.0, 0.0, 0.0, 0.0});  // the floor: full sky

  // The transmittance of the geometry the sampler actually sees: altitude and view cosine
  // rounded to float as the sampler takes them (the view angle recovered from the float
  // cosine in double, ~1e-16 rad off), the reference evaluated there. Its difference from the
  // end-to-end statistic is what rounding the inputs alone costs.
  std::vector<Geometry> float_set(set.begin(), set.end());
  for (Geometry& g : float_set) {
    g.altitude_m = static_cast<float>(g.altitude_m);
    const float mu = static_cast<float>(std::cos(g.view_zenith_deg * std::numbers::pi / 180.0));
    g.view_zenith_deg = std::acos(static_cast<double>(mu)) * 180.0 / std::numbers::pi;
  }
  const auto float_refs = sampler.has_transmittance() ? evaluate_batch(ref, float_set, c.threads)
                                                      : std::vector<SkySample>{};
  Stat transmittance, transmittance_float, day, all;
  std::vector<lut::SampledSky> samples(set.size());
  double ref_error = 0.0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const Geometry& g = set[i];
    const SkySample& r = refs[i];
    ref_error = std::max(ref_error, r.error_estimate);
    const auto s = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    samples[i] = s;
    if (sampler.has_transmittance()) {
      double e = 0.0;
      for (int ch = 0; ch < 3; ++ch) e = std::max(e, rel(s.transmittance[ch], r.transmittance[ch], 0.0));
      transmittance.add(e, g, i);
      double e_f = 0.0;
      for (int ch = 0; ch < 3; ++ch) e_f = std::max(e_f, rel(s.transmittance[ch], float_refs[i].transmittance[ch], 0.0));
      transmittance_float.add(e_f, g, i);
    }
    if (sampler.has_scattering()) {
      double e_day = 0.0, e_all = 0.0;
      bool lit = false;
      for (int ch = 0; ch < 3; ++ch) {
        const double want = held(r, ch);
        if (want > 0.0) {
          lit = true;
          e_day = std::max(e_day, rel(s.radiance[ch], want, 0.0));
        }
        e_all = std::max(e_all, rel(s.radiance[ch], want, 1e-4 * noon.radiance[ch]));
      }
      if (g.sun_zenith_deg <= 90.0 && lit) day.add(e_day, g, i);
      all.add(e_all, g, i);
    }
  }

  nlohmann::ordered_json j;
  j["lut"] = c.lut_dir.string();
  j["geometries"] = set.size();
  j["domain"] = {{"altitude_m", {h0, h1}}, {"sun_zenith_deg", {s0, s1}}};
  j["reference_tolerance"] = c.tolerance;
  j["reference_max_error_estimate"] = ref_error;
  if (sampler.has_transmittance()) {
    j["transmittance"] = transmittance.json();
    j["transmittance_at_float_inputs"] = transmittance_float.json();
  }
  if (sampler.has_scattering()) {
    j["radiance_sun_above_horizon"] = day.json();
    j["radiance_all_suns_floor_1e-4_noon"] = all.json();
  }
  if (c.json) {
    out << j.dump(2) << '\n';
    return;
  }
  auto line = [&](const char* name, const nlohmann::ordered_json& s) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-40s n=%-6zu median %.3e  p99 %.3e  max %.3e at (%.1f m, %.4f, %.2f, %.1f)\n",
                  name, s["count"].get<std::size_t>(), s["median"].get<double>(), s["p99"].get<double>(),
                  s["max"].get<double>(), s["max_at"]["altitude_m"].get<double>(),
                  s["max_at"]["view_zenith_deg"].get<double>(), s["max_at"]["sun_zenith_deg"].get<double>(),
                  s["max_at"]["azimuth_deg"].get<double>());
    out << buf;
  };
  out << "relative error of " << c.lut_dir.string() << " against the reference (tolerance "
      << c.tolerance << ", largest estimate " << ref_error << "), " << set.size() << " geometries, altitudes ["
      << h0 << ", " << h1 << "] m, sun zeniths [" << s0 << ", " << s1 << "] deg:\n";
  if (sampler.has_transmittance()) {
    line("transmittance", j["transmittance"]);
    line("transmittance, reference at float inputs", j["transmittance_at_float_inputs"]);
  }
  if (sampler.has_scattering()) {
    line("radiance, sun above the horizon", j["radiance_sun_above_horizon"]);
    line("radiance, all suns, floor 1e-4 x noon", j["radiance_all_suns_floor_1e-4_noon"]);
  }
  // --worst N: the geometries behind each maximum, with the sampled and reference values
  // in the channel with the largest error.
  auto worst = [&](const char* name, Stat& stat, bool radiance) {
    if (c.worst == 0) return;
    const std::size_t n = std::min(c.worst, stat.ranked.size());
    std::partial_sort(stat.ranked.begin(), stat.ranked.begin() + static_cast<std::ptrdiff_t>(n),
                      stat.ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    out << "worst " << n << ", " << name << ": error  altitude_m  view_zenith  sun_zenith  azimuth  sampled  reference  channel\n";
    for (std::size_t k = 0; k < n; ++k) {
      const auto [e, i] = stat.ranked[k];
      const Geometry& g = set[i];
      int ch = 0;  // the channel with the largest error
      double e_ch = -1.0;
      for (int k3 = 0; k3 < 3; ++k3) {
        const double e_k = radiance ? rel(samples[i].radiance[k3], held(refs[i], k3), 1e-4 * noon.radiance[k3])
                                    : rel(samples[i].transmittance[k3], refs[i].transmittance[k3], 0.0);
        if (e_k > e_ch) {
          e_ch = e_k;
          ch = k3;
        }
      }
      const double got = radiance ? samples[i].radiance[ch] : samples[i].transmittance[ch];
      const double want = radiance ? held(refs[i], ch) : refs[i].transmittance[ch];
      char buf[256];
      std::snprintf(buf, sizeof buf, "  %.3e  %9.1f  %9.4f  %7.3f  %6.1f  %.4e  %.4e  %d\n", e, g.altitude_m,
                    g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg, got, want, ch);
      out << buf;
    }
  };
  if (sampler.has_transmittance()) worst("transmittance", transmittance, false);
  if (sampler.has_scattering()) worst("radiance, all suns", all, true);
}

}  // namespace skylut::cli
