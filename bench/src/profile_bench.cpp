// run_profile_bench: per built-in profile, a bake (best of bake_runs), the GPU values on the
// profile's domain set (errors) and timed dispatches (cost), next to the full table's on the
// same set. The reference is evaluated once per distinct domain.
#include "skylut/bench/profile_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <numbers>

#include <nlohmann/json.hpp>

#include "skylut/accuracy/median.hpp"
#include "skylut/accuracy/statistics_json.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/atmosphere/number_text.hpp"
#include "skylut/scene_profiles/scene_profile.hpp"
#include "skylut/version.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::bench {
namespace {
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A timed dispatch of at least this many rays (the set repeated), so that fixed per-dispatch
// costs do not count as per-pixel costs (as run_sweep: ~200,000 rays, a 640 x 320 frame).
constexpr std::size_t kTimedRays = 200000;

std::uint64_t table_bytes(const generator::BakedTables& b) {
  std::uint64_t bytes = 0;
  for (const auto* t : {&b.transmittance, &b.scattering})
    if (*t) bytes += (*t)->pixels.size() * ((*t)->meta.precision == lut_formats::Precision::float16 ? 2u : 4u);
  return bytes;
}

std::string sizes_text(const generator::BakeOptions& o) {
  std::string s;
  if (o.transmittance)
    s += "T " + std::to_string(o.transmittance_size_mu) + "x" + std::to_string(o.transmittance_size_r);
  if (o.scattering)
    s += std::string(s.empty() ? "" : ", ") + "S " + std::to_string(o.scattering_size_r) + "x" +
         std::to_string(o.scattering_size_mu) + "x" + std::to_string(o.scattering_size_mu_s) + "x" +
         std::to_string(o.scattering_size_nu);
  return s;
}

struct Domain {
  double h0, h1, s0, s1;
  bool operator<(const Domain& o) const {
    return std::tie(h0, h1, s0, s1) < std::tie(o.h0, o.h1, o.s0, o.s1);
  }
};

struct DomainReference {
  std::vector<reference::Geometry> set;
  std::vector<reference::SkySample> values;
  std::vector<render::SkyQuery> queries, timed;
};

std::vector<RuntimeValue> values_of(const render::QueryRun& run) {
  std::vector<RuntimeValue> v(run.results.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      v[i].radiance[c] = run.results[i].radiance[c];
      v[i].transmittance[c] = run.results[i].transmittance[c];
    }
  return v;
}

// The reference with its radiance restricted to the components a table holds.
std::vector<reference::SkySample> held(const std::vector<reference::SkySample>& ref, bool rayleigh, bool mie) {
  std::vector<reference::SkySample> out = ref;
  for (reference::SkySample& s : out)
    for (int c = 0; c < 3; ++c) s.radiance[c] = (rayleigh ? s.rayleigh[c] : 0.0) + (mie ? s.mie[c] : 0.0);
  return out;
}

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", 100.0 * v);
  return b;
}

std::string mib(std::uint64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f MiB", double(bytes) / (1024.0 * 1024.0));
  return b;
}
}  // namespace

ProfileBench run_profile_bench(const atmosphere::Atmosphere& atmosphere, const SweepOptions& o) {
  const auto t0 = Clock::now();
  const auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  ProfileBench out;
  RunInfo& info = out.info;
  info.atmosphere = atmosphere.name;
  info.repetitions = o.repetitions;
  info.bake_runs = o.bake_runs;
  info.version = kVersion;
  info.geometries = kGeometries;
  info.reference_tolerance = o.tolerance;
  info.date_utc = utc_now();
  vulkan::ComputeContext context = vulkan::ComputeContext::create();
  info.vulkan_device = context.device_name();
  info.vulkan_driver = context.driver_info();
  const bool timestamps = context.has_timestamps();
  generator::OpenClGenerator generator(o.opencl_device);
  info.opencl_device = generator.device_name();
  say("devices: OpenCL " + info.opencl_device + ", Vulkan " + info.vulkan_device);

  // Bakes: one per profile in its turn (its tables are needed), then bake_runs - 1 rounds over
  // every profile, alternating the order, so that the machine's load drifting during the run
  // reaches all profiles alike (as run_sweep); the best kernel time of each is kept.
  struct BakeJob {
    generator::BakeOptions options;
    double kernel_s = 0, wall_s = 0;
    void keep(const generator::BakeTiming& t) {
      const double k = t.transmittance_kernel_s + t.scattering_kernel_s;
      if (kernel_s == 0 || k < kernel_s) kernel_s = k;
      if (wall_s == 0 || t.wall_s < wall_s) wall_s = t.wall_s;
    }
  };
  std::vector<BakeJob> bake_jobs;  // [0]: the full tables, then one per row (in row order)
  generator::BakeOptions full_options;
  full_options.device = o.opencl_device;
  full_options = generator::apply_profile(full_options, scene_profiles::builtin_profile("full"), atmosphere);
  say("full: baking");
  generator::BakedTables full = generator.bake(atmosphere, full_options);
  bake_jobs.push_back({full_options});
  bake_jobs.back().keep(full.timing);
  const std::uint64_t full_bytes = table_bytes(full);
  render::GpuSky full_sky(context, runtime_cpp::make_engine_tables(atmosphere, full.transmittance, full.scattering));
  full = generator::BakedTables{};

  std::map<Domain, DomainReference> references;
  const reference::ReferenceIntegrator integrator(atmosphere, reference::ReferenceOptions{o.tolerance});
  const reference::SkySample noon = integrator.evaluate(reference::Geometry{0.0, 0.0, 0.0, 0.0});
  double ref_s = 0;
  auto reference_for = [&](const Domain& d) -> DomainReference& {
    auto it = references.find(d);
    if (it != references.end()) return it->second;
    const auto tr = Clock::now();
    DomainReference r;
    r.set = reference::domain_geometry_set(atmosphere.bottom_radius_m, d.h0, d.h1, d.s0, d.s1, kGeometries);
    r.values = reference::evaluate_batch(integrator, r.set, o.threads);
    for (const reference::Geometry& g : r.set) {
      const double k = std::numbers::pi / 180.0;
      r.queries.push_back({static_cast<float>(g.altitude_m), static_cast<float>(std::cos(g.view_zenith_deg * k)),
                           static_cast<float>(std::cos(g.sun_zenith_deg * k)),
                           static_cast<float>(std::clamp(reference::view_sun_cosine(g), -1.0, 1.0)), render::kWholeRay});
    }
    while (r.timed.size() < kTimedRays) r.timed.insert(r.timed.end(), r.queries.begin(), r.queries.end());
    for (const reference::SkySample& s : r.values) info.reference_max_error_estimate = std::max(info.reference_max_error_estimate, s.error_estimate);
    ref_s += seconds_since(tr);
    char line[160];
    std::snprintf(line, sizeof line, "reference: %zu geometries, altitudes [%g, %g] m, suns [%g, %g] deg, %.1f s",
                  r.set.size(), d.h0, d.h1, d.s0, d.s1, seconds_since(tr));
    say(line);
    return references[d] = std::move(r);
  };

  struct Timed {
    std::size_t row;
    std::unique_ptr<render::GpuSky> sky;
    const DomainReference* ref;
    std::vector<double> ms, full_ms;
  };
  std::vector<Timed> timed;
  for (const std::string& name : scene_profiles::builtin_profile_names()) {
    if (name == "space") continue;  // the full domain: the full table itself (docs)
    const scene_profiles::SceneProfile profile = scene_profiles::builtin_profile(name);
    generator::BakeOptions options;
    options.device = o.opencl_device;
    options = generator::apply_profile(options, profile, atmosphere);
    ProfileRow row;
    row.profile = name;
    row.scattering = options.scattering;
    row.sizes = sizes_text(options);
    row.components = options.scattering ? (options.rayleigh && options.mie ? "rayleigh,mie" : options.rayleigh ? "rayleigh" : "mie") : "";
    const scene_profiles::Range h = profile.altitudes(atmosphere);
    const Domain d{h.min, h.max, std::min(profile.sun_zenith_deg.min, 120.0), std::min(profile.sun_zenith_deg.max, 120.0)};
    row.domain = "altitudes [" + atmosphere::number_text(d.h0) + ", " + atmosphere::number_text(d.h1) + "] m, sun zeniths [" +
                 atmosphere::number_text(d.s0) + ", " + atmosphere::number_text(d.s1) + "] deg";
    say(name + ": baking " + row.sizes);
    generator::BakedTables baked = generator.bake(atmosphere, options);
    bake_jobs.push_back({options});
    bake_jobs.back().keep(baked.timing);
    row.table_bytes = table_bytes(baked);
    row.full_table_bytes = full_bytes;
    DomainReference& ref = reference_for(d);
    auto sky = std::make_unique<render::GpuSky>(context, runtime_cpp::make_engine_tables(atmosphere, baked.transmittance, baked.scattering));
    const render::QueryOptions values{.method = render::Method::lut, .radiance_only = false};
    // The full table (both components) against the whole reference.
    const SkyErrors full_errors = sky_errors(ref.set, ref.values, noon, values_of(full_sky.evaluate(ref.queries, values)));
    row.full_sun_up = full_errors.sun_up;
    row.full_all_suns = full_errors.all_suns;
    row.full_transmittance = full_errors.transmittance;
    if (options.scattering && options.transmittance) {
      const SkyErrors e = sky_errors(ref.set, held(ref.values, options.rayleigh, options.mie), noon,
                                     values_of(sky->evaluate(ref.queries, values)));
      row.sun_up = e.sun_up;
      row.all_suns = e.all_suns;
      row.transmittance = e.transmittance;
      char line[200];
      std::snprintf(line, sizeof line, "%s: %s, sun-up median %s p99 %s (full table %s, %s)", name.c_str(),
                    mib(row.table_bytes).c_str(), pct(row.sun_up.median).c_str(), pct(row.sun_up.p99).c_str(),
                    pct(row.full_sun_up.median).c_str(), pct(row.full_sun_up.p99).c_str());
      say(line);
      timed.push_back({out.rows.size(), std::move(sky), &ref, {}, {}});
    }
    out.rows.push_back(std::move(row));
  }
  // The cost: rounds alternating the profile's and the full table's dispatch on the same rays,
  // radiance only; per round the second of two back-to-back dispatches (as run_sweep).
  for (int round = 0; round < o.repetitions; ++round) {
    say("timing round " + std::to_string(round + 1) + "/" + std::to_string(o.repetitions));
    for (Timed& t : timed) {
      const render::QueryOptions q{.method = render::Method::lut, .radiance_only = true, .repetitions = 2};
      auto ms = [&](render::GpuSky& sky) {
        const render::QueryRun run = sky.evaluate(t.ref->timed, q);
        return timestamps && !run.timing.gpu_ms.empty() ? run.timing.gpu_ms.back() : run.timing.wall_ms / 2;
      };
      if (round % 2 == 0) {
        t.ms.push_back(ms(*t.sky));
        t.full_ms.push_back(ms(full_sky));
      } else {
        t.full_ms.push_back(ms(full_sky));
        t.ms.push_back(ms(*t.sky));
      }
    }
  }
  for (int round = 1; round < o.bake_runs; ++round) {
    say("bake round " + std::to_string(round + 1) + "/" + std::to_string(o.bake_runs));
    for (std::size_t n = 0; n < bake_jobs.size(); ++n) {
      BakeJob& b = bake_jobs[round % 2 == 0 ? n : bake_jobs.size() - 1 - n];
      b.keep(generator.bake(atmosphere, b.options).timing);
    }
  }
  out.full_bake_kernel_s = bake_jobs[0].kernel_s;
  out.full_bake_wall_s = bake_jobs[0].wall_s;
  for (std::size_t k = 0; k < out.rows.size(); ++k) {
    out.rows[k].bake_kernel_s = bake_jobs[k + 1].kernel_s;
    out.rows[k].bake_wall_s = bake_jobs[k + 1].wall_s;
  }
  for (const Timed& t : timed) {
    const double rays = static_cast<double>(t.ref->timed.size());
    out.rows[t.row].ns_per_pixel = accuracy::median(t.ms) * 1e6 / rays;
    out.rows[t.row].full_ns_per_pixel = accuracy::median(t.full_ms) * 1e6 / rays;
  }
  info.reference_s = ref_s;
  info.wall_s = seconds_since(t0);
  return out;
}

std::string profiles_json(const ProfileBench& b) {
  Json rows = Json::array();
  for (const ProfileRow& r : b.rows) {
    Json j;
    j["profile"] = r.profile;
    j["domain"] = r.domain;
    j["components"] = r.components;
    j["sizes"] = r.sizes;
    j["bake_kernel_s"] = r.bake_kernel_s;
    j["bake_wall_s"] = r.bake_wall_s;
    j["table_bytes"] = r.table_bytes;
    j["full_table_bytes"] = r.full_table_bytes;
    j["bytes_ratio_full_over_profile"] = r.table_bytes ? double(r.full_table_bytes) / double(r.table_bytes) : 0.0;
    if (r.scattering) {
      j["ns_per_pixel"] = r.ns_per_pixel;
      j["full_ns_per_pixel"] = r.full_ns_per_pixel;
      j["rel_err_median"] = r.sun_up.median;
      j["rel_err_p99"] = r.sun_up.p99;
      j["rel_err_max"] = r.sun_up.max;
      j["sun_up"] = accuracy::statistics_json(r.sun_up);
      j["all_suns_floor_1e-4_noon"] = accuracy::statistics_json(r.all_suns);
      j["transmittance"] = accuracy::statistics_json(r.transmittance);
    }
    j["full_sun_up"] = accuracy::statistics_json(r.full_sun_up);
    j["full_all_suns_floor_1e-4_noon"] = accuracy::statistics_json(r.full_all_suns);
    j["full_transmittance"] = accuracy::statistics_json(r.full_transmittance);
    rows.push_back(j);
  }
  Json j;
  j["date_utc"] = b.info.date_utc;
  j["skylut_version"] = b.info.version;
  j["atmosphere"] = b.info.atmosphere;
  j["opencl_device"] = b.info.opencl_device;
  j["vulkan_device"] = b.info.vulkan_device;
  j["vulkan_driver"] = b.info.vulkan_driver;
  j["repetitions"] = b.info.repetitions;
  j["bake_runs"] = b.info.bake_runs;
  j["geometries_per_domain"] = b.info.geometries;
  j["reference_tolerance"] = b.info.reference_tolerance;
  j["reference_max_error_estimate"] = b.info.reference_max_error_estimate;
  j["full_bake_kernel_s"] = b.full_bake_kernel_s;
  j["full_bake_wall_s"] = b.full_bake_wall_s;
  j["wall_s"] = b.info.wall_s;
  j["rows"] = rows;
  return j.dump(2) + "\n";
}

std::string profiles_csv(const ProfileBench& b) {
  std::string out = "profile,sizes,components,bake_kernel_s,bake_wall_s,table_bytes,full_table_bytes,ns_per_pixel,"
                    "full_ns_per_pixel,rel_err_median,rel_err_p99,rel_err_max,full_rel_err_median,full_rel_err_p99,"
                    "full_rel_err_max\n";
  char line[512];
  for (const ProfileRow& r : b.rows) {
    std::snprintf(line, sizeof line, "%s,\"%s\",\"%s\",%.6g,%.6g,%llu,%llu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                  r.profile.c_str(), r.sizes.c_str(), r.components.c_str(), r.bake_kernel_s, r.bake_wall_s,
                  static_cast<unsigned long long>(r.table_bytes), static_cast<unsigned long long>(r.full_table_bytes),
                  r.ns_per_pixel, r.full_ns_per_pixel, r.sun_up.median, r.sun_up.p99, r.sun_up.max,
                  r.full_sun_up.median, r.full_sun_up.p99, r.full_sun_up.max);
    out += line;
  }
  return out;
}

std::string profiles_markdown(const ProfileBench& b) {
  std::string s;
  char line[1024];
  std::snprintf(line, sizeof line,
                "Generated by `skylut bench --profiles` on %s (skylut %s, atmosphere `%s`; OpenCL %s; Vulkan %s). "
                "Each profile's tables against the full (default) tables on the same %zu geometries inside the "
                "profile's domain (sun zeniths capped at 120 deg), errors relative to the reference (tolerance %g) "
                "of the components the profile holds, sun above the horizon; GPU cost: median of %d rounds, the "
                "two tables alternating; bakes: best of %d. The full tables bake in %.3f s (kernels), %.2f s wall.\n\n",
                b.info.date_utc.c_str(), b.info.version.c_str(), b.info.atmosphere.c_str(), b.info.opencl_device.c_str(),
                b.info.vulkan_device.c_str(), b.info.geometries, b.info.reference_tolerance, b.info.repetitions,
                b.info.bake_runs, b.full_bake_kernel_s, b.full_bake_wall_s);
  s += line;
  s += "| profile | domain | sizes | bake kernels | bytes (full / profile) | GPU ns/pixel (profile vs full) | "
       "sky median: profile / full | sky p99: profile / full | sky max: profile / full |\n";
  s += "|---|---|---|---|---|---|---|---|---|\n";
  for (const ProfileRow& r : b.rows) {
    const double ratio = r.table_bytes ? double(r.full_table_bytes) / double(r.table_bytes) : 0.0;
    if (r.scattering)
      std::snprintf(line, sizeof line, "| `%s` | %s%s | %s | %.3f s | %s (%.2fx fewer) | %.0f vs %.0f (%.2fx) | %s / %s | %s / %s | %s / %s |\n",
                    r.profile.c_str(), r.domain.c_str(), r.components == "rayleigh,mie" ? "" : (", " + r.components + " only").c_str(),
                    r.sizes.c_str(), r.bake_kernel_s, mib(r.table_bytes).c_str(), ratio, r.ns_per_pixel,
                    r.full_ns_per_pixel, r.full_ns_per_pixel > 0 ? r.ns_per_pixel / r.full_ns_per_pixel : 0.0,
                    pct(r.sun_up.median).c_str(), pct(r.full_sun_up.median).c_str(), pct(r.sun_up.p99).c_str(),
                    pct(r.full_sun_up.p99).c_str(), pct(r.sun_up.max).c_str(), pct(r.full_sun_up.max).c_str());
    else
      std::snprintf(line, sizeof line, "| `%s` | (no sky table) | %s | %.3f s | %s (%.2fx fewer) | — | — | — | — |\n",
                    r.profile.c_str(), r.sizes.c_str(), r.bake_kernel_s, mib(r.table_bytes).c_str(), ratio);
    s += line;
  }
  s += "\n`space` is the full domain (the full tables themselves) and is not repeated. Files: `profiles.json`, "
       "`profiles.csv` in the run's `--out` directory.\n";
  return s;
}

std::string replace_profiles_section(const std::string& document, const std::string& section) {
  return replace_section_between(document, section, kProfilesBeginMarker, kProfilesEndMarker);
}

}  // namespace skylut::bench
