// GPU cost per pixel of the GLSL runtime's methods against their error (docs/benchmarks.md
// "The sky on the GPU"): the tables with hardware and with manual filtering, and the GLSL
// ray-march at Smutny 2021's 16 x 8 steps up to a converged 256 x 64, on the Vulkan device
// (lavapipe here). Each benchmark evaluates the 10,000 rays of the fixed accuracy set
// (skylut geometry-set) as one dispatch; its time is the median GPU time of the dispatches
// (timestamp queries), its counters the cost per ray and the sky's error against the double
// reference: sun-up radiance median/p99/max and the all-suns p99 (floor 1e-4 x noon).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <benchmark/benchmark.h>

#include "skylut/generator/generator.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/reference/sky_irradiance.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"

namespace {
using namespace skylut;

struct Setup {
  atmosphere::Atmosphere atmosphere = atmosphere::preset_atmosphere("earth");
  std::optional<vulkan::ComputeContext> context;
  std::optional<render::GpuSky> sky;
  std::optional<runtime_cpp::CpuSampler> cpu;  // the same tables on the CPU
  std::vector<reference::Geometry> set;
  std::vector<render::SkyQuery> queries;
  std::vector<reference::SkySample> reference;
  reference::SkySample noon;
  std::string error;
};

Setup& setup() {
  static Setup s = [] {
    Setup x;
    try {
      x.context.emplace(vulkan::ComputeContext::create());
      const auto baked = generator::OpenClGenerator().bake(x.atmosphere, generator::BakeOptions{});
      x.sky.emplace(*x.context, runtime_cpp::make_engine_tables(x.atmosphere, baked.transmittance, baked.scattering));
      x.cpu.emplace(x.atmosphere, baked.transmittance, baked.scattering);
    } catch (const std::exception& e) {
      x.error = e.what();
      return x;
    }
    x.set = reference::accuracy_geometry_set(x.atmosphere.bottom_radius_m, x.atmosphere.thickness_m(), 10000);
    for (const auto& g : x.set) {
      const double d = std::numbers::pi / 180.0;
      const double vz = g.view_zenith_deg * d, sz = g.sun_zenith_deg * d;
      x.queries.push_back({float(g.altitude_m), float(std::cos(vz)), float(std::cos(sz)),
                           float(std::clamp(reference::view_sun_cosine(g), -1.0, 1.0)), render::kWholeRay});
    }
    const reference::ReferenceIntegrator ref(x.atmosphere, reference::ReferenceOptions{1e-8});
    x.reference = reference::evaluate_batch(ref, x.set);
    x.noon = ref.evaluate(reference::Geometry{0, 0, 0, 0});
    return x;
  }();
  return s;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size())))];
}

void run(benchmark::State& state, render::Method method, int view_steps, int light_steps, int copies) {
  Setup& s = setup();
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  render::QueryOptions o{.method = method, .view_steps = view_steps, .light_steps = light_steps,
                      .radiance_only = true, .repetitions = 5};
  // The set repeated `copies` times: one dispatch as large as a frame, so fixed per-dispatch
  // costs do not count as per-pixel costs; errors are taken on the first copy.
  std::vector<render::SkyQuery> queries;
  for (int k = 0; k < copies; ++k) queries.insert(queries.end(), s.queries.begin(), s.queries.end());
  render::QueryRun last;
  for (auto _ : state) {
    last = s.sky->evaluate(queries, o);
    state.SetIterationTime(last.timing.gpu_ms_median * 1e-3);
  }
  std::vector<double> day, all;
  double day_max = 0;
  for (std::size_t i = 0; i < s.set.size(); ++i) {
    const reference::SkySample& r = s.reference[i];
    double e_day = 0, e_all = 0;
    for (int c = 0; c < 3; ++c) {
      const double got = last.results[i].radiance[c], want = r.radiance[c];
      if (want > 0) e_day = std::max(e_day, std::abs(got - want) / want);
      e_all = std::max(e_all, std::abs(got - want) / std::max(want, 1e-4 * s.noon.radiance[c]));
    }
    if (s.set[i].sun_zenith_deg <= 90.0 && r.radiance[0] > 0) {
      day.push_back(e_day);
      day_max = std::max(day_max, e_day);
    }
    all.push_back(e_all);
  }
  state.counters["ns_per_pixel"] = last.timing.gpu_ms_median * 1e6 / double(queries.size());
  state.counters["rays"] = double(queries.size());
  state.counters["rel_err_median"] = percentile(day, 0.5);
  state.counters["rel_err_p99"] = percentile(day, 0.99);
  state.counters["rel_err_max"] = day_max;
  state.counters["all_suns_p99"] = percentile(all, 0.99);
  state.SetLabel(s.context->device_name());
}

int copies(const benchmark::State& state) { return static_cast<int>(state.range(0)); }
void BM_TablesHardwareFiltering(benchmark::State& state) { run(state, render::Method::lut, 16, 8, copies(state)); }
void BM_TablesManualFiltering(benchmark::State& state) { run(state, render::Method::lut_manual, 16, 8, copies(state)); }
void BM_Raymarch(benchmark::State& state) {
  run(state, render::Method::raymarch, static_cast<int>(state.range(1)), static_cast<int>(state.range(2)), copies(state));
}

// copies = 20: 200,000 rays per dispatch, about a 640 x 320 frame.
BENCHMARK(BM_TablesHardwareFiltering)->ArgName("copies")->Arg(1)->Arg(20)
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_TablesManualFiltering)->ArgName("copies")->Arg(1)->Arg(20)
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
// Smutny 2021's 16 x 8, then finer settings up to one that converges on this set.
BENCHMARK(BM_Raymarch)->ArgNames({"copies", "view", "light"})
    ->Args({1, 16, 8})->Args({20, 16, 8})->Args({1, 32, 16})->Args({1, 64, 16})->Args({1, 128, 32})
    ->Args({1, 256, 64})->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);

// Sky irradiance (docs/glsl_api.md "Sky irradiance"), default rule, on the ground: surfaces
// facing up with the sun at 30, 60 and 88 deg and a wall facing away from a sun 30 deg up.
struct Surface {
  double sun_zenith_deg, normal_zenith_deg, normal_azimuth_deg;
};
const std::vector<Surface>& irradiance_surfaces() {
  static const std::vector<Surface> s{{30, 0, 0}, {60, 0, 0}, {88, 0, 0}, {30, 90, 180}};
  return s;
}
// The reference's converged irradiance of each surface (computed once).
const std::vector<atmosphere::Rgb>& irradiance_reference() {
  static const std::vector<atmosphere::Rgb> want = [] {
    std::vector<atmosphere::Rgb> w;
    const reference::ReferenceIntegrator ref(setup().atmosphere, reference::ReferenceOptions{1e-6});
    for (const Surface& s : irradiance_surfaces())
      w.push_back(reference::sky_irradiance(ref, {0.0, s.sun_zenith_deg, s.normal_zenith_deg, s.normal_azimuth_deg})
                      .irradiance);
    return w;
  }();
  return want;
}
double max_rel(const atmosphere::Rgb& got, const atmosphere::Rgb& want) {
  double e = 0;
  for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(got[c] - want[c]) / want[c]);
  return e;
}

// The GLSL runtime, one invocation per node slot (skylut_sky_irradiance_node) and the sum on
// the host: GPU time per surface, and the largest error against the reference.
void BM_SkyIrradianceGpuSlots(benchmark::State& state) {
  Setup& s = setup();
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  const int slots = render::irradiance_slots();
  std::vector<render::SkyQuery> queries;
  for (const Surface& f : irradiance_surfaces()) {
    const double d = std::numbers::pi / 180.0;
    for (int slot = 0; slot < slots; ++slot) {
      render::SkyQuery q;
      q.mu = float(std::cos(f.normal_zenith_deg * d));
      q.mu_s = float(std::cos(f.sun_zenith_deg * d));
      q.nu = float(std::cos(f.normal_zenith_deg * d) * std::cos(f.sun_zenith_deg * d) +
                   std::sin(f.normal_zenith_deg * d) * std::sin(f.sun_zenith_deg * d) * std::cos(f.normal_azimuth_deg * d));
      q.distance_m = 0.0f;
      for (int c = 0; c < 3; ++c) q.ground_albedo[c] = float(s.atmosphere.ground_albedo[c]);
      q.irradiance_slot = slot;
      queries.push_back(q);
    }
  }
  const render::QueryOptions o{.method = render::Method::irradiance, .repetitions = 5};
  render::QueryRun last;
  for (auto _ : state) {
    last = s.sky->evaluate(queries, o);
    state.SetIterationTime(last.timing.gpu_ms_median * 1e-3);
  }
  double worst = 0;
  for (std::size_t i = 0; i < irradiance_surfaces().size(); ++i) {
    atmosphere::Rgb sum{};
    for (int slot = 0; slot < slots; ++slot)
      for (int c = 0; c < 3; ++c) sum[c] += last.results[i * slots + slot].radiance[c];
    worst = std::max(worst, max_rel(sum, irradiance_reference()[i]));
  }
  state.counters["us_per_surface"] = last.timing.gpu_ms_median * 1e3 / double(irradiance_surfaces().size());
  state.counters["rel_err_max"] = worst;
  state.SetLabel(s.context->device_name());
}
BENCHMARK(BM_SkyIrradianceGpuSlots)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

// The CPU sampler's sky_irradiance (one thread): surfaces per second (items), error as above.
void BM_SkyIrradianceCpuSampler(benchmark::State& state) {
  Setup& s = setup();
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  double worst = 0;
  for (auto _ : state)
    for (std::size_t i = 0; i < irradiance_surfaces().size(); ++i) {
      const Surface& f = irradiance_surfaces()[i];
      const atmosphere::Rgb e = s.cpu->sky_irradiance(0.0, f.sun_zenith_deg, f.normal_zenith_deg, f.normal_azimuth_deg);
      benchmark::DoNotOptimize(e);
      worst = std::max(worst, max_rel(e, irradiance_reference()[i]));
    }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(irradiance_surfaces().size()));
  state.counters["rel_err_max"] = worst;
}
BENCHMARK(BM_SkyIrradianceCpuSampler)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
