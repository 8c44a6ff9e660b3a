// Cost of baking the default `earth` tables on the OpenCL device (PoCL here), and of the
// double reference computing the same texels, for the speed-up docs/benchmarks.md quotes.
// Counters: kernel_s (device time from OpenCL profiling events), wall_s (whole bake() call,
// kernels cached), texels; the reference benchmark extrapolates from a sample of texels.
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "skylut/generator/generator.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/lut_formats/lut_file.hpp"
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

// The write phase of a default bake, per compression: the default earth tables (baked once)
// written as a bake writes them, with lut_formats::write_table_files (the scattering parts split
// out, content hash, compression, fsync, rename and the whole-file SHA-256 the manifest records,
// the files side by side). Arguments: compression (0 zip, 1 zips, 2 none), zlib
// level, writer threads (0: one per hardware thread). Counters: MiB written, and the ratio of
// the files to the float texels (1.0 = no gain).
const generator::BakedTables& earth_tables() {
  static const generator::BakedTables baked = [] {
    const generator::OpenClGenerator gen;
    return gen.bake(earth(), generator::BakeOptions{});
  }();
  return baked;
}

void BM_WriteEarthTables(benchmark::State& state) {
  if (generator::list_opencl_devices().empty()) {
    state.SkipWithError("no OpenCL device");
    return;
  }
  const auto& baked = earth_tables();
  lut_formats::WriteOptions w;
  w.compression = state.range(0) == 0   ? lut_formats::Compression::zip
                  : state.range(0) == 1 ? lut_formats::Compression::zips
                                        : lut_formats::Compression::none;
  w.zip_level = static_cast<int>(state.range(1));
  w.threads = static_cast<int>(state.range(2));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("skylut_bench_write_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  double bytes = 0.0, texel_bytes = 0.0;
  for (auto _ : state) {
    bytes = texel_bytes = 0.0;
    const std::map<std::string, lut_formats::WrittenFile> written =
        lut_formats::write_table_files(dir, &*baked.transmittance, &*baked.scattering, w);
    for (const auto& [file, info] : written) bytes += double(info.bytes);
    texel_bytes = double(baked.transmittance->pixels.size() + baked.scattering->pixels.size()) * sizeof(float);
  }
  std::filesystem::remove_all(dir);
  state.counters["MiB"] = bytes / (1024.0 * 1024.0);
  state.counters["file_to_texels"] = bytes / texel_bytes;
  state.SetLabel(std::string(lut_formats::to_string(w.compression)) + " level " +
                 std::to_string(w.zip_level) + " threads " + std::to_string(w.threads));
}
BENCHMARK(BM_WriteEarthTables)
    ->ArgNames({"compression", "level", "threads"})
    ->Args({0, 6, 1})   // zlib's default level, one thread: the writes before this benchmark
    ->Args({0, 6, 0})
    ->Args({0, 4, 0})
    ->Args({0, 1, 0})   // the default (lut_formats::kDefaultZipLevel, all threads)
    ->Args({0, 1, 1})
    ->Args({1, 1, 0})
    ->Args({2, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
