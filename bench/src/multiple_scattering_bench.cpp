// skylut bench --multiple-scattering (bench/multiple_scattering_bench.hpp): each bake method's
// kernel time and total-radiance error against single scattering plus the Monte Carlo orders.
#include "skylut/bench/multiple_scattering_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut/accuracy/statistics_json.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/multiple_scattering.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/version.hpp"

namespace skylut::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFloor = 1e-4;  // of the noon zenith total radiance, as the twilight statistics

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", 100.0 * v);
  return b;
}

// The full sky of the reference at each geometry, and the floor per channel.
struct FullSky {
  std::vector<atmosphere::Rgb> total;
  double sigma3 = 0;  // median over the set of 3 standard errors of `multiple` / max(total, floor)
};

FullSky full_sky(const std::vector<reference::Geometry>& set, const reference::ReferenceIntegrator& ref,
                 const reference::MultipleScatteringTracer& tracer, const atmosphere::Rgb& floor) {
  FullSky out;
  std::vector<double> sigma;
  for (const auto& g : set) {
    const reference::SkySample single = ref.evaluate(g);
    const reference::MultipleScatteringSample multiple = tracer.evaluate(g);
    atmosphere::Rgb t{};
    double s = 0.0;
    for (int c = 0; c < 3; ++c) {
      t[c] = single.radiance[c] + multiple.multiple.radiance[c];
      s = std::max(s, 3.0 * multiple.multiple.standard_error[c] / std::max(t[c], floor[c]));
    }
    out.total.push_back(t);
    sigma.push_back(s);
  }
  out.sigma3 = accuracy::quantile(sigma, 0.5);
  return out;
}

accuracy::ErrorStatistics errors(const runtime_cpp::CpuSampler& sampler, const std::vector<reference::Geometry>& set,
                                 const FullSky& sky, const atmosphere::Rgb& floor) {
  accuracy::ErrorAccumulator acc;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto& g = set[i];
    const auto lut = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    atmosphere::Rgb got{};
    for (int c = 0; c < 3; ++c) got[c] = lut.radiance[c];
    acc.add(accuracy::floored_error(got, sky.total[i], floor), g, i);
  }
  return acc.statistics();
}

}  // namespace

std::vector<reference::Geometry> multiple_scattering_sun_up_set() {
  std::vector<reference::Geometry> out;
  for (double h : {0.0, 3000.0, 20000.0})
    for (double sun : {0.0, 45.0, 75.0, 88.0})
      for (double view : {0.0, 60.0, 85.0, 120.0})
        for (double azimuth : {0.0, 150.0}) out.push_back({h, view, sun, azimuth});
  return out;
}

std::vector<reference::Geometry> multiple_scattering_twilight_set() {
  std::vector<reference::Geometry> out;
  for (double h : {10.0, 5000.0})
    for (double sun : {90.0, 92.0, 95.0})
      for (double view : {80.0, 88.0, 90.0, 92.0})
        for (double azimuth : {0.0, 180.0}) out.push_back({h, view, sun, azimuth});
  return out;
}

MultipleScatteringBench run_multiple_scattering_bench(const atmosphere::Atmosphere& atmosphere,
                                                      const SweepOptions& o, long paths) {
  const auto t0 = Clock::now();
  const auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  MultipleScatteringBench out;
  RunInfo& info = out.info;
  info.atmosphere = atmosphere.name;
  info.bake_runs = o.bake_runs;
  info.version = kVersion;
  info.date_utc = utc_now();
  out.paths = paths;
  const std::vector<reference::Geometry> sun_up = multiple_scattering_sun_up_set(),
                                         twilight = multiple_scattering_twilight_set();
  out.sun_up_geometries = sun_up.size();
  out.twilight_geometries = twilight.size();

  const reference::ReferenceIntegrator ref(atmosphere);
  reference::MultipleScatteringOptions mo;
  mo.paths = paths;
  const reference::MultipleScatteringTracer tracer(atmosphere, mo);
  atmosphere::Rgb floor{};
  {
    const reference::Geometry noon{0.0, 0.0, 0.0, 0.0};
    const FullSky n = full_sky({noon}, ref, tracer, floor);
    for (int c = 0; c < 3; ++c) floor[c] = kFloor * n.total[0][c];
  }
  say("reference: " + std::to_string(sun_up.size() + twilight.size()) + " geometries, " + std::to_string(paths) +
      " paths per channel");
  const FullSky sky_up = full_sky(sun_up, ref, tracer, floor), sky_tw = full_sky(twilight, ref, tracer, floor);
  out.reference_3sigma_sun_up = sky_up.sigma3;
  out.reference_3sigma_twilight = sky_tw.sigma3;

  generator::OpenClGenerator gen(o.opencl_device);
  info.opencl_device = gen.device_name();
  // The methods' bakes in rounds (none, approx, orders, none, ...), each method's best kept: the
  // ratios then compare bakes minutes apart at most, not one method's bakes against another's
  // made later on a machine whose load has changed.
  using generator::MultipleScattering;
  const std::vector<MultipleScattering> methods{MultipleScattering::none, MultipleScattering::approx,
                                                MultipleScattering::orders};
  std::vector<MultipleScatteringRow> rows(methods.size());
  std::vector<generator::BakedTables> best(methods.size());
  for (int run = 0; run < std::max(1, o.bake_runs); ++run)
    for (std::size_t i = 0; i < methods.size(); ++i) {
      generator::BakeOptions bo;
      bo.multiple_scattering = methods[i];
      MultipleScatteringRow& row = rows[i];
      row.method = generator::to_string(methods[i]);
      generator::BakedTables t = gen.bake(atmosphere, bo);
      const double k =
          t.timing.transmittance_kernel_s + t.timing.scattering_kernel_s + t.timing.multiple_scattering_kernel_s;
      if (run == 0 || k < row.bake_kernel_s) {
        row.bake_kernel_s = k;
        row.multiple_scattering_kernel_s = t.timing.multiple_scattering_kernel_s;
        row.orders = t.timing.multiple_scattering_orders;
        best[i] = std::move(t);
      }
    }
  for (std::size_t i = 0; i < methods.size(); ++i) {
    MultipleScatteringRow& row = rows[i];
    const runtime_cpp::CpuSampler sampler(atmosphere, best[i].transmittance, best[i].scattering);
    row.sun_up = errors(sampler, sun_up, sky_up, floor);
    row.twilight = errors(sampler, twilight, sky_tw, floor);
    say(row.method + ": kernels " + std::to_string(row.bake_kernel_s) + " s, sun-up median " + pct(row.sun_up.median) +
        ", twilight median " + pct(row.twilight.median));
    out.rows.push_back(std::move(row));
  }
  info.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

std::string multiple_scattering_json(const MultipleScatteringBench& b) {
  nlohmann::ordered_json j;
  j["date_utc"] = b.info.date_utc;
  j["skylut_version"] = b.info.version;
  j["atmosphere"] = b.info.atmosphere;
  j["opencl_device"] = b.info.opencl_device;
  j["bake_runs"] = b.info.bake_runs;
  j["paths"] = b.paths;
  j["sun_up_geometries"] = b.sun_up_geometries;
  j["twilight_geometries"] = b.twilight_geometries;
  j["reference_3sigma_sun_up_median"] = b.reference_3sigma_sun_up;
  j["reference_3sigma_twilight_median"] = b.reference_3sigma_twilight;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const double none_s = b.rows.empty() ? 0.0 : b.rows.front().bake_kernel_s;
  for (const MultipleScatteringRow& r : b.rows) {
    nlohmann::ordered_json x;
    x["method"] = r.method;
    x["orders"] = r.orders;
    x["bake_kernel_s"] = r.bake_kernel_s;
    x["multiple_scattering_kernel_s"] = r.multiple_scattering_kernel_s;
    x["bake_kernel_ratio"] = none_s > 0 ? r.bake_kernel_s / none_s : 0.0;
    x["sun_up"] = accuracy::statistics_json(r.sun_up);
    x["twilight"] = accuracy::statistics_json(r.twilight);
    rows.push_back(x);
  }
  j["rows"] = rows;
  j["wall_s"] = b.info.wall_s;
  return j.dump(2) + "\n";
}

std::string multiple_scattering_markdown(const MultipleScatteringBench& b) {
  std::string s;
  char line[1024];
  std::snprintf(line, sizeof line,
                "Generated by `skylut bench --multiple-scattering` on %s (skylut %s, atmosphere `%s`; OpenCL %s). "
                "Each method's default tables (CPU sampler) against single scattering plus the Monte Carlo multiple "
                "scattering (%ld paths per channel): %zu sun-up geometries (cameras at 0, 3 and 20 km, sun zeniths "
                "0-88 deg) and %zu twilight ones (10 m and 5 km, sun zeniths 90-95 deg), errors the largest over "
                "the channels relative to max(reference, 1e-4 x noon). The reference's own 3-sigma error has a "
                "median of %s (sun up) and %s (twilight). Bake kernels: the best of %d bakes per method in this run "
                "(in rounds of one bake per method), "
                "and their ratio to `none`.\n\n",
                b.info.date_utc.c_str(), b.info.version.c_str(), b.info.atmosphere.c_str(), b.info.opencl_device.c_str(),
                b.paths, b.sun_up_geometries, b.twilight_geometries, pct(b.reference_3sigma_sun_up).c_str(),
                pct(b.reference_3sigma_twilight).c_str(), b.info.bake_runs);
  s += line;
  s += "| method | orders | bake kernels | ratio | sun up: median / p99 / max | twilight: median / p99 / max |\n";
  s += "|---|---|---|---|---|---|\n";
  const double none_s = b.rows.empty() ? 0.0 : b.rows.front().bake_kernel_s;
  for (const MultipleScatteringRow& r : b.rows) {
    std::snprintf(line, sizeof line, "| `%s` | %s | %.2f s | %.2fx | %s / %s / %s | %s / %s / %s |\n", r.method.c_str(),
                  r.orders > 0 ? std::to_string(r.orders).c_str() : "—", r.bake_kernel_s,
                  none_s > 0 ? r.bake_kernel_s / none_s : 0.0, pct(r.sun_up.median).c_str(), pct(r.sun_up.p99).c_str(),
                  pct(r.sun_up.max).c_str(), pct(r.twilight.median).c_str(), pct(r.twilight.p99).c_str(),
                  pct(r.twilight.max).c_str());
    s += line;
  }
  s += "\nFile: `multiple_scattering.json` in the run's `--out` directory.\n";
  return s;
}

std::string replace_multiple_scattering_section(const std::string& document, const std::string& section) {
  return replace_section_between(document, section, kMultipleScatteringBeginMarker, kMultipleScatteringEndMarker);
}

}  // namespace skylut::bench
