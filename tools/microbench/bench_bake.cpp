// Cost of baking the default `earth` tables on the OpenCL device (PoCL here), and of the
// double reference computing the same texels, for the speed-up docs/benchmarks.md quotes.
// Counters: kernel_s (device time from OpenCL profiling events), wall_s (whole bake() call,
// kernels cached), texels; the reference benchmark extrapolates from a sample of texels.
#include <cmath>
#include <numbers>

#include <benchmark/benchmark.h>

#include "skylut/generator/generator.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"

namespace {
using namespace skylut;

const atmosphere::Atmosphere& earth() {
  static const auto a = atmosphere::preset_atmosphere("earth");
  return a;
}

void BM_BakeEarthDefault(benchmark::State& state) {
  if (generator::list_opencl_devices().empty()) {
    state.SkipWithError("no OpenCL device");
    return;
  }
  const generator::OpenClGenerator gen;
  generator::BakeOptions o;
  gen.bake(earth(), o);  // warm-up: first launch, caches
  double kernel = 0, wall = 0;
  for (auto _ : state) {
    const auto baked = gen.bake(earth(), o);
    kernel += baked.timing.transmittance_kernel_s + baked.timing.scattering_kernel_s;
    wall += baked.timing.wall_s;
    state.SetIterationTime(baked.timing.wall_s);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["kernel_s"] = kernel / n;
  state.counters["wall_s"] = wall / n;
  state.counters["texels"] = double(o.scattering_size_r) * o.scattering_size_mu *
                             o.scattering_size_mu_s * o.scattering_size_nu +
                             double(o.transmittance_size_mu) * o.transmittance_size_r;
  state.SetLabel(gen.device_name());
}
BENCHMARK(BM_BakeEarthDefault)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(3);

// The reference at the default tolerance on every 499th texel of the default scattering table
// (all rows and suns), one thread; `s_for_whole_table` extrapolates to all its texels.
void BM_ReferenceSameTexels(benchmark::State& state) {
  const generator::BakeOptions o;
  const reference::ReferenceIntegrator ref(earth());
  const auto rows = lut_formats::view_texels(earth(), o.scattering_size_r, o.scattering_size_mu);
  // Sun cosines per (altitude, sun) texel: each altitude's axis starts at its own horizon.
  const auto mus = lut_formats::scattering_mu_s(earth(), o.scattering_size_r, o.scattering_size_mu_s);
  const long total = long(o.scattering_size_r) * o.scattering_size_mu * o.scattering_size_mu_s *
                     o.scattering_size_nu;
  std::vector<reference::Geometry> sample;
  for (long i = 0; i < total; i += 499) {
    const int i_nu = int(i % o.scattering_size_nu);
    const auto i_mus = std::size_t(i / o.scattering_size_nu % o.scattering_size_mu_s);
    const auto i_row = std::size_t(i / (o.scattering_size_nu * o.scattering_size_mu_s));
    const auto& row = rows[i_row];
    const double mu_s = mus[i_row / std::size_t(o.scattering_size_mu) * std::size_t(o.scattering_size_mu_s) + i_mus];
    const double nu = lut_formats::scattering_nu(i_nu, o.scattering_size_nu, row.mu, mu_s);
    const lut_formats::TexelAngles t = lut_formats::texel_angles(row.altitude_m, row.mu, mu_s, nu);
    sample.push_back({t.altitude_m, t.view_zenith_deg, t.sun_zenith_deg, t.azimuth_deg});
  }
  for (auto _ : state)
    for (const auto& g : sample) benchmark::DoNotOptimize(ref.evaluate(g));
  state.counters["texels_sampled"] = double(sample.size());
  state.counters["s_for_whole_table"] = benchmark::Counter(
      double(sample.size()) / double(total), benchmark::Counter::kIsIterationInvariantRate |
                                                 benchmark::Counter::kInvert);
}
BENCHMARK(BM_ReferenceSameTexels)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
