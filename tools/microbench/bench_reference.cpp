// Cost of the double reference: the 10,000-geometry accuracy set at the default tolerance
// (the figure docs/benchmarks.md quotes), and single geometries against the tolerance.
#include <cmath>

#include <benchmark/benchmark.h>

#include "skylut/reference/geometry_set.hpp"
#include "skylut/reference/reference.hpp"

namespace {

const skylut::atmosphere::Atmosphere& earth() {
  static const auto a = skylut::atmosphere::preset_atmosphere("earth");
  return a;
}

// Whole batch, threads = state.range(0); one iteration is the full 10,000 set.
void BM_Reference10kBatch(benchmark::State& state) {
  const skylut::reference::ReferenceIntegrator ref(earth());
  const auto set = skylut::reference::accuracy_geometry_set(earth().bottom_radius_m, earth().thickness_m());
  long evaluations = 0;
  for (auto _ : state) {
    const auto out = skylut::reference::evaluate_batch(ref, set, static_cast<unsigned>(state.range(0)));
    for (const auto& s : out) evaluations += s.evaluations;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["geometries_per_s"] =
      benchmark::Counter(double(set.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["density_evals_per_geometry"] =
      double(evaluations) / double(set.size() * state.iterations());
}
BENCHMARK(BM_Reference10kBatch)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)
    ->UseRealTime();

// One thread over the first 500 geometries of the set, per requested tolerance (1e-k).
void BM_ReferenceTolerance(benchmark::State& state) {
  const double tol = std::pow(10.0, -double(state.range(0)));
  const skylut::reference::ReferenceIntegrator ref(earth(), skylut::reference::ReferenceOptions{tol});
  const auto set =
      skylut::reference::accuracy_geometry_set(earth().bottom_radius_m, earth().thickness_m(), 500);
  for (auto _ : state)
    for (const auto& g : set) benchmark::DoNotOptimize(ref.evaluate(g));
  state.counters["geometries_per_s"] =
      benchmark::Counter(double(set.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReferenceTolerance)->DenseRange(3, 11, 2)->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
