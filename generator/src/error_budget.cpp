// `skylut bake --error-budget PCT`: the smallest tables whose verified p99 meets a budget.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "skylut/generator/generator.hpp"
#include "verify_baked.hpp"

namespace skylut::generator {
namespace {

// An axis scaled by `factor`: a one-texel (fixed) axis stays 1, others keep at least `lo`
// texels and, where the mapping splits them at the horizon, an even count.
int scaled_axis(int size, double factor, int lo, bool even) {
  if (size <= 1) return size;
  int n = std::max(lo, static_cast<int>(std::lround(size * factor)));
  if (even && n % 2 != 0) ++n;
  return n;
}

// Quadrature nodes grow with the axes above factor 1 (a dense atmosphere's error is often the
// quadrature's, docs/accuracy.md), rounded up to the rule's multiple of 8, at most 192.
int scaled_nodes(int nodes, double factor) {
  if (factor <= 1.0) return nodes;
  const int n = 8 * static_cast<int>(std::ceil(nodes * factor / 8.0));
  return std::min(n, 192);
}

}  // namespace

const std::vector<double>& error_budget_factors() {
  // Steps of 1/8 below 1 (bytes fall by ~40 % per step at 0.875, the fourth power of the axis
  // factor for the 4D table), then 1.25x per step up to 2 (16x the bytes): beyond that a bake
  // takes minutes and the error is rarely the table size's.
  static const std::vector<double> factors{0.375, 0.5, 0.625, 0.75, 0.875, 1.0, 1.25, 1.5, 1.75, 2.0};
  return factors;
}

BakeOptions scaled_bake_options(const BakeOptions& o, double factor) {
  BakeOptions s = o;
  s.transmittance_size_mu = scaled_axis(o.transmittance_size_mu, factor, 4, true);
  s.transmittance_size_r = scaled_axis(o.transmittance_size_r, factor, 2, false);
  s.scattering_size_r = scaled_axis(o.scattering_size_r, factor, 2, false);
  s.scattering_size_mu = scaled_axis(o.scattering_size_mu, factor, 4, true);
  s.scattering_size_mu_s = scaled_axis(o.scattering_size_mu_s, factor, 2, false);
  s.scattering_size_nu = scaled_axis(o.scattering_size_nu, factor, 2, false);
  s.transmittance_samples = scaled_nodes(o.transmittance_samples, factor);
  s.scattering_samples = scaled_nodes(o.scattering_samples, factor);
  return s;
}

std::uint64_t table_texel_bytes(const BakeOptions& o) {
  std::uint64_t bytes = 0;
  if (o.transmittance)  // optical depth RGB, float32 (docs/lut_format.md)
    bytes += 3ull * 4ull * static_cast<std::uint64_t>(o.transmittance_size_mu) * static_cast<std::uint64_t>(o.transmittance_size_r);
  if (o.scattering) {  // Rayleigh RGB and Mie RGB, the components baked, at their precision
    const std::uint64_t channels = 3ull * ((o.rayleigh ? 1 : 0) + (o.mie ? 1 : 0));
    const std::uint64_t per = o.scattering_precision == lut_formats::Precision::float16 ? 2 : 4;
    bytes += channels * per * static_cast<std::uint64_t>(o.scattering_size_r) * static_cast<std::uint64_t>(o.scattering_size_mu) *
             static_cast<std::uint64_t>(o.scattering_size_mu_s) * static_cast<std::uint64_t>(o.scattering_size_nu);
  }
  return bytes;
}

ErrorBudgetChoice choose_error_budget_sizes(const atmosphere::Atmosphere& atmosphere, const BakeOptions& options,
                                            const DirectoryBakeOptions& directory, double p99_pct,
                                            const std::function<void(const SizeTrial&)>& on_trial,
                                            const BakeProgress& progress) {
  if (directory.verify_samples == 0)
    throw std::invalid_argument("--error-budget needs a verification: drop --verify 0");
  if (!(p99_pct > 0.0)) throw std::invalid_argument("--error-budget: expected a positive per cent");
  const std::uint64_t max_bytes = directory.max_bytes ? directory.max_bytes : default_max_bake_bytes();
  const std::vector<double>& factors = error_budget_factors();
  const auto one = std::find(factors.begin(), factors.end(), 1.0);
  const OpenClGenerator generator(options.device);

  ErrorBudgetChoice choice;
  auto trial = [&](double factor) -> SizeTrial {
    SizeTrial t;
    t.factor = factor;
    t.options = scaled_bake_options(options, factor);
    validate_bake_options(t.options);
    t.texel_bytes = table_texel_bytes(t.options);
    t.estimate_bytes = estimate_bake_bytes(t.options);
    if (t.estimate_bytes <= max_bytes) {
      BakedTables baked = generator.bake(atmosphere, t.options, progress);
      t.verification = detail::verify_baked_tables(atmosphere, std::move(baked.transmittance),
                                                   std::move(baked.scattering), directory, progress);
      t.p99 = detail::judged_p99(*t.verification);
      t.meets = 100.0 * t.p99 <= p99_pct;
    }
    choice.trials.push_back(t);
    if (on_trial) on_trial(t);
    return t;
  };

  auto at = one;
  SizeTrial t = trial(*at);
  while (!t.verification && at != factors.begin()) t = trial(*--at);  // over max_bytes: smaller
  if (t.meets) {
    // Down while the smaller candidate still meets the budget.
    choice.chosen = t.options;
    while (at != factors.begin()) {
      t = trial(*--at);
      if (!t.meets) break;
      choice.chosen = t.options;
    }
    return choice;
  }
  // Up until one meets it, the ladder ends or the memory estimate passes max_bytes (larger
  // candidates need more memory still).
  while (t.verification && at + 1 != factors.end() && *at >= 1.0) {
    t = trial(*++at);
    if (t.meets) {
      choice.chosen = t.options;
      return choice;
    }
  }
  const SizeTrial* best = nullptr;
  for (const SizeTrial& c : choice.trials)
    if (c.verification && (!best || c.p99 < best->p99)) best = &c;
  char text[400];
  if (!best)
    throw std::invalid_argument("--error-budget: even the smallest candidate's memory estimate (" +
                                std::to_string(choice.trials.back().estimate_bytes) + " bytes) exceeds --max-bytes " +
                                std::to_string(max_bytes));
  std::snprintf(text, sizeof text,
                "no table size meets --error-budget %.4g %% (axes scaled x%.4g to x%.4g, bake memory within %llu "
                "bytes): the best of %zu candidates tried, %dx%dx%dx%d scattering and %dx%d transmittance (%llu texel bytes), measured p99 %.4g %%: "
                "nothing was written",
                p99_pct, factors.front(), factors.back(), static_cast<unsigned long long>(max_bytes),
                choice.trials.size(),
                best->options.scattering_size_r, best->options.scattering_size_mu,
                best->options.scattering_size_mu_s, best->options.scattering_size_nu,
                best->options.transmittance_size_mu, best->options.transmittance_size_r,
                static_cast<unsigned long long>(best->texel_bytes), 100.0 * best->p99);
  throw VerificationFailed(text, *best->verification);
}

}  // namespace skylut::generator
