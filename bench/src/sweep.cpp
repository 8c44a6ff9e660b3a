// run_sweep: the reference once per geometry set (or from its cache), then per configuration
// the bake (OpenCL), the runtime's values on the fixed set and on the twilight set (one dispatch
// each, full output) for the errors, and the timed dispatches on the fixed set (radiance only, as
// a renderer asks) for the cost.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>

#include <openssl/evp.h>

#include "skylut/accuracy/float_inputs.hpp"
#include "skylut/accuracy/median.hpp"
#include "skylut/bench/bench_suite.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/render/image_output.hpp"
#include "skylut/version.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::bench {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A timed dispatch should take at least this long, so that fixed per-dispatch costs do not
// count as per-pixel costs: the set is repeated up to kMaxCopies times (200,000 rays, about a
// 640 x 320 frame).
constexpr double kTargetDispatchMs = 250.0;
constexpr int kMaxCopies = 20;

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string sha256_hex(const std::string& text) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(text.data(), text.size(), md, &n, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed (OpenSSL)");
  std::string out;
  char buf[3];
  for (unsigned int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", md[i]);
    out += buf;
  }
  return out;
}

struct ReferenceData {
  std::vector<reference::Geometry> set;
  std::vector<reference::SkySample> values;
  reference::SkySample noon;
  std::vector<atmosphere::Rgb> transmittance_at_float;  // at the runtime's float32 inputs (not cached)
  double max_error_estimate = 0;
  bool from_cache = false;
  double seconds = 0;
};

constexpr const char* kCacheMagic = "skylut-bench-reference-cache 1";

// What the cached values depend on: the atmosphere, every geometry, the tolerance and the
// code (the skylut version).
std::string cache_key(const atmosphere::Atmosphere& atmosphere, const std::vector<reference::Geometry>& set, double tolerance) {
  std::string text = std::string(kCacheMagic) + "\n" + kVersion + "\n" + atmosphere::atmosphere_to_json(atmosphere) + "\n" +
                     hex(tolerance) + "\n";
  for (const reference::Geometry& g : set)
    text += hex(g.altitude_m) + " " + hex(g.view_zenith_deg) + " " + hex(g.sun_zenith_deg) + " " + hex(g.azimuth_deg) + "\n";
  return sha256_hex(text);
}

std::string sample_line(const reference::SkySample& s) {
  std::string line;
  for (int c = 0; c < 3; ++c) line += hex(s.transmittance[c]) + " ";
  for (int c = 0; c < 3; ++c) line += hex(s.rayleigh[c]) + " ";
  for (int c = 0; c < 3; ++c) line += hex(s.mie[c]) + " ";
  for (int c = 0; c < 3; ++c) line += hex(s.radiance[c]) + " ";
  line += hex(s.error_estimate);
  return line;
}

bool parse_sample(const std::string& line, reference::SkySample& s) {
  std::istringstream in(line);
  std::array<std::string, 13> w;
  for (auto& x : w)
    if (!(in >> x)) return false;
  double v[13];
  for (int k = 0; k < 13; ++k) {
    char* end = nullptr;
    v[k] = std::strtod(w[static_cast<std::size_t>(k)].c_str(), &end);
    if (end == w[static_cast<std::size_t>(k)].c_str() || *end != '\0' || !std::isfinite(v[k])) return false;
  }
  for (int c = 0; c < 3; ++c) {
    s.transmittance[c] = v[c];
    s.rayleigh[c] = v[3 + c];
    s.mie[c] = v[6 + c];
    s.radiance[c] = v[9 + c];
  }
  s.error_estimate = v[12];
  return true;
}

// Reads the cache; false (and nothing changed) when it is missing, stale or damaged.
bool read_cache(const fs::path& file, const std::string& key, std::size_t n, ReferenceData& ref) {
  std::ifstream in(file);
  if (!in) return false;
  std::string line;
  if (!std::getline(in, line) || line != std::string(kCacheMagic) + " " + key) return false;
  reference::SkySample noon;
  if (!std::getline(in, line) || !parse_sample(line, noon)) return false;
  std::vector<reference::SkySample> values(n);
  for (auto& v : values)
    if (!std::getline(in, line) || !parse_sample(line, v)) return false;
  if (std::getline(in, line) && !line.empty()) return false;
  ref.noon = noon;
  ref.values = std::move(values);
  return true;
}

void write_cache(const fs::path& file, const std::string& key, const ReferenceData& ref) {
  render::StagedFiles files;
  {
    std::ofstream out(files.stage(file), std::ios::binary);
    out << kCacheMagic << " " << key << "\n" << sample_line(ref.noon) << "\n";
    for (const reference::SkySample& s : ref.values) out << sample_line(s) << "\n";
    if (!out.flush()) throw std::runtime_error(file.string() + ": cannot write the reference cache");
  }
  files.commit();
}

// `name` ("fixed set", "twilight set") labels the progress lines.
ReferenceData reference(const atmosphere::Atmosphere& atmosphere, const SweepOptions& o,
                        std::vector<reference::Geometry> set, const std::string& name) {
  const auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  const auto t0 = Clock::now();
  ReferenceData ref;
  ref.set = std::move(set);
  const std::string key = cache_key(atmosphere, ref.set, o.tolerance);
  const fs::path file = o.cache_dir.empty() ? fs::path() : o.cache_dir / ("reference-" + key.substr(0, 16) + ".cache");
  if (!file.empty() && read_cache(file, key, ref.set.size(), ref)) {
    ref.from_cache = true;
    say("reference, " + name + ": " + std::to_string(ref.set.size()) + " geometries from the cache " + file.string());
  } else {
    const reference::ReferenceIntegrator integrator(atmosphere, reference::ReferenceOptions{o.tolerance});
    std::size_t last = 0;
    ref.values = reference::evaluate_batch(integrator, ref.set, o.threads, [&](std::size_t done, std::size_t total) {
      if (done >= last + total / 10) {  // reported every 0.5 s; printed every tenth
        last = done;
        say("reference, " + name + ": " + std::to_string(done) + "/" + std::to_string(total));
      }
    });
    ref.noon = integrator.evaluate(reference::Geometry{0.0, 0.0, 0.0, 0.0});
    char line[128];
    std::snprintf(line, sizeof line, "reference, %s: %zu geometries in %.1f s", name.c_str(), ref.set.size(),
                  seconds_since(t0));
    say(line);
    if (!file.empty()) {
      write_cache(file, key, ref);
      say("reference, " + name + ": cached in " + file.string());
    }
  }
  for (const reference::SkySample& s : ref.values) ref.max_error_estimate = std::max(ref.max_error_estimate, s.error_estimate);
  // The reference at the float32 inputs the runtime receives (as `skylut accuracy` evaluates it).
  const reference::ReferenceIntegrator at_float(atmosphere, reference::ReferenceOptions{o.tolerance});
  for (const reference::SkySample& s :
       reference::evaluate_batch(at_float, accuracy::float_input_geometries(ref.set), o.threads))
    ref.transmittance_at_float.push_back(s.transmittance);
  ref.seconds = seconds_since(t0);
  return ref;
}

double load_average() {
  double l[1] = {-1};
  return getloadavg(l, 1) == 1 ? l[0] : -1.0;
}

std::string percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100.0 * v);
  return buf;
}

// The values of one method on the set: one dispatch with every output (radiance and
// transmittance), compared with the reference; and how many copies of the set a timed
// dispatch needs to take at least kTargetDispatchMs (estimated from this dispatch, which also
// computes the components: an overestimate of the radiance-only time).
struct Values {
  SkyErrors errors;
  int copies = 1;
};

Values evaluate_values(render::GpuSky& sky, render::Method method, int view_steps, int light_steps,
                       const std::vector<render::SkyQuery>& queries, const ReferenceData& ref, bool timestamps) {
  render::QueryOptions o{.method = method, .view_steps = view_steps, .light_steps = light_steps,
                      .sun_disc = false, .radiance_only = false, .repetitions = 1};
  const render::QueryRun run = sky.evaluate(queries, o);
  std::vector<RuntimeValue> got(run.results.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      got[i].radiance[c] = run.results[i].radiance[c];
      got[i].transmittance[c] = run.results[i].transmittance[c];
    }
  Values v;
  v.errors = sky_errors(ref.set, ref.values, ref.noon, got, &ref.transmittance_at_float);
  const double probe_ms = timestamps ? run.timing.gpu_ms_median : run.timing.wall_ms;
  v.copies =
      std::clamp(probe_ms > 0 ? static_cast<int>(std::ceil(kTargetDispatchMs / probe_ms)) : kMaxCopies, 1, kMaxCopies);
  return v;
}

// The runtime's queries for a geometry set, in its order.
std::vector<render::SkyQuery> queries_of(const std::vector<reference::Geometry>& set) {
  std::vector<render::SkyQuery> queries;
  queries.reserve(set.size());
  for (const reference::Geometry& g : set) {
    const double d = std::numbers::pi / 180.0;
    queries.push_back({static_cast<float>(g.altitude_m), static_cast<float>(std::cos(g.view_zenith_deg * d)),
                       static_cast<float>(std::cos(g.sun_zenith_deg * d)),
                       static_cast<float>(std::clamp(reference::view_sun_cosine(g), -1.0, 1.0)), render::kWholeRay});
  }
  return queries;
}

// One table configuration's bakes: its first row, its options, the timings of its bakes.
struct BakeJob {
  std::size_t row;
  generator::BakeOptions options;
  std::vector<generator::BakeTiming> timings;
};

// One row's timing: the GpuSky that evaluates it and the per-round times.
struct Job {
  std::size_t row;
  render::GpuSky* sky;
  render::Method method;
  int view_steps, light_steps, copies;
  std::vector<double> ms;  // one per round
};

std::string result_line(const std::string& where, const Result& r, bool with_cost) {
  char line[320];
  std::snprintf(line, sizeof line, "%s %s: %s%ssun-up median %s p99 %s max %s; twilight p99 %s max %s", where.c_str(),
                r.method.c_str(),
                with_cost ? std::to_string(static_cast<long long>(std::llround(r.ns_per_pixel))).c_str() : "",
                with_cost ? " ns/pixel, " : "", percent(r.errors.sun_up.median).c_str(),
                percent(r.errors.sun_up.p99).c_str(), percent(r.errors.sun_up.max).c_str(),
                percent(r.twilight_errors.all_suns.p99).c_str(), percent(r.twilight_errors.all_suns.max).c_str());
  std::string note = non_finite_note(r.errors);
  if (const std::string t = non_finite_note(r.twilight_errors); !t.empty()) note += (note.empty() ? "" : "; ") + ("twilight set: " + t);
  return note.empty() ? std::string(line) : std::string(line) + ", " + note;
}

}  // namespace

Sweep run_sweep(const atmosphere::Atmosphere& atmosphere, const SweepOptions& o) {
  const auto t0 = Clock::now();
  const auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  Sweep sweep;
  RunInfo& info = sweep.info;
  info.date_utc = utc_now();
  info.atmosphere = atmosphere.name;
  info.repetitions = o.repetitions;
  info.bake_runs = o.bake_runs;
  info.version = kVersion;
  info.load_start = load_average();

  // Devices first: a missing one fails before the reference's seconds are spent.
  vulkan::ComputeContext context = vulkan::ComputeContext::create();
  info.vulkan_device = context.device_name();
  info.vulkan_driver = context.driver_info();
  const bool timestamps = context.has_timestamps();
  say("Vulkan device " + info.vulkan_device + (timestamps ? "" : " (no timestamps: host wall time)"));
  const bool any_tables = std::any_of(o.configs.begin(), o.configs.end(), [](const Config& c) { return c.tables; });
  std::optional<generator::OpenClGenerator> generator;
  if (any_tables) {
    generator.emplace(o.opencl_device);
    info.opencl_device = generator->device_name();
    say("OpenCL device " + info.opencl_device);
  }

  const ReferenceData ref = reference(
      atmosphere, o, reference::accuracy_geometry_set(atmosphere.bottom_radius_m, atmosphere.thickness_m(), kGeometries),
      "fixed set");
  // The golden and the blue hour (docs/accuracy.md "Twilight"): suns at zenith 85-100 deg, views
  // near the horizon, cameras near the ground, where tables are weakest.
  const ReferenceData twilight = reference(
      atmosphere, o,
      reference::focus_geometry_set(reference::GeometryFocus::twilight, atmosphere.bottom_radius_m, 0.0,
                                    atmosphere.thickness_m(), 0.0, 180.0, kGeometries),
      "twilight set");
  info.geometries = ref.set.size();
  info.twilight_geometries = twilight.set.size();
  info.reference_tolerance = o.tolerance;
  info.reference_max_error_estimate = std::max(ref.max_error_estimate, twilight.max_error_estimate);
  info.reference_s = ref.seconds + twilight.seconds;
  info.reference_from_cache = ref.from_cache && twilight.from_cache;

  const std::vector<render::SkyQuery> queries = queries_of(ref.set);
  const std::vector<render::SkyQuery> twilight_queries = queries_of(twilight.set);

  // Phase 1, per configuration: bake, upload, the values and their errors. Every GpuSky is
  // kept for phase 2.
  std::vector<std::unique_ptr<render::GpuSky>> skies;
  render::GpuSky* raymarch_sky = nullptr;  // one for every ray-march setting (its programs stay compiled)
  std::vector<Job> jobs;
  std::vector<BakeJob> bakes;
  const std::size_t total = o.configs.size();
  for (std::size_t k = 0; k < total; ++k) {
    const Config& c = o.configs[k];
    const std::string where = "[" + std::to_string(k + 1) + "/" + std::to_string(total) + "] " + c.id;
    if (!c.tables) {
      if (!raymarch_sky) {
        skies.push_back(std::make_unique<render::GpuSky>(context, runtime_cpp::make_engine_tables(atmosphere, std::nullopt, std::nullopt)));
        raymarch_sky = skies.back().get();
      }
      Result r;
      r.method = render::to_string(render::Method::raymarch);
      r.config = c;
      const Values v = evaluate_values(*raymarch_sky, render::Method::raymarch, c.view_steps, c.light_steps, queries, ref,
                                       timestamps);
      r.errors = v.errors;
      r.twilight_errors = evaluate_values(*raymarch_sky, render::Method::raymarch, c.view_steps, c.light_steps,
                                          twilight_queries, twilight, timestamps).errors;
      say(result_line(where, r, false));
      jobs.push_back({sweep.results.size(), raymarch_sky, render::Method::raymarch, c.view_steps, c.light_steps, v.copies, {}});
      sweep.results.push_back(std::move(r));
      continue;
    }
    generator::BakeOptions bake = c.bake;
    bake.device = o.opencl_device;
    say(where + ": baking " + c.label);
    Result base;
    base.config = c;
    generator::BakedTables baked = generator->bake(atmosphere, bake);  // the first of bake_runs (the others: phase 2)
    for (const std::string& w : baked.timing.warnings) say(where + ": warning: " + w);
    {
      char line[160];
      std::snprintf(line, sizeof line, "%s: bake kernels %.3f s, wall %.3f s", where.c_str(),
                    baked.timing.transmittance_kernel_s + baked.timing.scattering_kernel_s, baked.timing.wall_s);
      say(line);
    }
    bakes.push_back({sweep.results.size(), bake, {baked.timing}});
    const auto bytes_per_value = [](const lut_formats::Table& t) -> std::uint64_t {
      return t.meta.precision == lut_formats::Precision::float16 ? 2 : 4;
    };
    base.transmittance_texels = static_cast<std::uint64_t>(baked.transmittance->meta.width()) *
                                static_cast<std::uint64_t>(baked.transmittance->meta.height());
    base.scattering_texels = static_cast<std::uint64_t>(baked.scattering->meta.width()) *
                             static_cast<std::uint64_t>(baked.scattering->meta.height());
    base.table_bytes = baked.transmittance->pixels.size() * bytes_per_value(*baked.transmittance) +
                       baked.scattering->pixels.size() * bytes_per_value(*baked.scattering);
    runtime_cpp::EngineTables engine = runtime_cpp::make_engine_tables(atmosphere, baked.transmittance, baked.scattering);
    baked = generator::BakedTables{};  // the float copies are in `engine` now
    for (const auto* t : {&engine.transmittance, &engine.scattering_rayleigh, &engine.scattering_mie})
      if (*t) base.gpu_bytes += (*t)->bytes();
    skies.push_back(std::make_unique<render::GpuSky>(context, std::move(engine)));
    render::GpuSky& sky = *skies.back();
    std::vector<render::Method> methods = {render::Method::lut};
    if (c.manual) methods.push_back(render::Method::lut_manual);
    for (render::Method method : methods) {
      Result r = base;
      r.method = render::to_string(method);
      const Values v = evaluate_values(sky, method, 16, 8, queries, ref, timestamps);
      r.errors = v.errors;
      r.twilight_errors = evaluate_values(sky, method, 16, 8, twilight_queries, twilight, timestamps).errors;
      say(result_line(where, r, false));
      jobs.push_back({sweep.results.size(), &sky, method, 16, 8, v.copies, {}});
      sweep.results.push_back(std::move(r));
    }
  }

  // Phase 2, the cost: `repetitions` rounds, each timing every row once (forwards, then
  // backwards, alternately), so that the machine's load drifting during the run reaches all
  // rows alike. Per round and row: two back-to-back dispatches, the second timed (the first
  // warms the caches).
  std::map<int, std::vector<render::SkyQuery>> repeated;
  for (const Job& j : jobs)
    if (!repeated.count(j.copies)) {
      auto& big = repeated[j.copies];
      big.reserve(queries.size() * static_cast<std::size_t>(j.copies));
      for (int k = 0; k < j.copies; ++k) big.insert(big.end(), queries.begin(), queries.end());
    }
  // The further bakes (bake_runs - 1 rounds of every table configuration, timing only) are
  // spread between the timing rounds for the same reason; the best of each is kept.
  int bake_rounds_done = 1;
  for (int round = 0; round < o.repetitions; ++round) {
    say("timing round " + std::to_string(round + 1) + "/" + std::to_string(o.repetitions) + " (" +
        std::to_string(jobs.size()) + " rows)");
    for (std::size_t n = 0; n < jobs.size(); ++n) {
      Job& j = jobs[round % 2 == 0 ? n : jobs.size() - 1 - n];
      render::QueryOptions q{.method = j.method, .view_steps = j.view_steps, .light_steps = j.light_steps,
                          .sun_disc = false, .radiance_only = true, .repetitions = 2};
      const render::QueryRun run = j.sky->evaluate(repeated[j.copies], q);
      j.ms.push_back(timestamps && !run.timing.gpu_ms.empty() ? run.timing.gpu_ms.back() : run.timing.wall_ms / 2);
    }
    // Bake round b (1 .. bake_runs - 1) after timing round floor(b R / B) - 1; the rest at the end.
    while (bake_rounds_done < o.bake_runs &&
           (round + 1 >= bake_rounds_done * o.repetitions / o.bake_runs || round + 1 == o.repetitions)) {
      say("bake round " + std::to_string(bake_rounds_done + 1) + "/" + std::to_string(o.bake_runs) + " (" +
          std::to_string(bakes.size()) + " tables)");
      for (std::size_t n = 0; n < bakes.size(); ++n) {
        BakeJob& b = bakes[bake_rounds_done % 2 == 0 ? n : bakes.size() - 1 - n];
        b.timings.push_back(generator->bake(atmosphere, b.options).timing);
      }
      ++bake_rounds_done;
    }
  }
  for (const BakeJob& b : bakes) {
    Result best;
    for (std::size_t k = 0; k < b.timings.size(); ++k) {
      const generator::BakeTiming& t = b.timings[k];
      const double kernel = t.transmittance_kernel_s + t.scattering_kernel_s;
      if (k == 0 || kernel < best.bake_kernel_s) {
        best.bake_kernel_s = kernel;
        best.bake_transmittance_kernel_s = t.transmittance_kernel_s;
        best.bake_scattering_kernel_s = t.scattering_kernel_s;
      }
      best.bake_wall_s = k == 0 ? t.wall_s : std::min(best.bake_wall_s, t.wall_s);
    }
    for (Result& r : sweep.results)
      if (r.config.tables && r.config.id == sweep.results[b.row].config.id) {
        r.bake_runs = static_cast<int>(b.timings.size());
        r.bake_kernel_s = best.bake_kernel_s;
        r.bake_transmittance_kernel_s = best.bake_transmittance_kernel_s;
        r.bake_scattering_kernel_s = best.bake_scattering_kernel_s;
        r.bake_wall_s = best.bake_wall_s;
      }
  }
  for (std::size_t n = 0; n < jobs.size(); ++n) {
    const Job& j = jobs[n];
    Result& r = sweep.results[j.row];
    const double rays = static_cast<double>(repeated[j.copies].size());
    r.ns_per_pixel = accuracy::median(j.ms) * 1e6 / rays;
    r.ns_per_pixel_min = *std::min_element(j.ms.begin(), j.ms.end()) * 1e6 / rays;
    r.ns_per_pixel_max = *std::max_element(j.ms.begin(), j.ms.end()) * 1e6 / rays;
    r.rays_per_dispatch = repeated[j.copies].size();
    r.dispatches = o.repetitions;
    r.cost_clock = timestamps ? "gpu-timestamps" : "host-wall";
    say(result_line("[" + std::to_string(n + 1) + "/" + std::to_string(jobs.size()) + "] " + r.config.id, r, true));
  }
  if (!sweep.results.empty()) info.sun_up_geometries = sweep.results.front().errors.sun_up.count;
  info.load_end = load_average();
  info.wall_s = seconds_since(t0);
  return sweep;
}

}  // namespace skylut::bench
