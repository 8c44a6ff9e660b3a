// The error statistics of one runtime configuration and the analysis of a sweep: the Pareto
// front of error against GPU cost, whether each ray-march setting is dominated by a table
// setting, how bake time grows with texels and quadrature nodes, and the knees of the curves.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut/bench/bench_suite.hpp"

namespace skylut::bench {
namespace {

bool is_table(const Result& r) { return r.config.tables; }

// Least squares y = a + sum_k b_k x_k (k < 2) by the normal equations; false if singular.
bool least_squares(const std::vector<std::array<double, 2>>& x, const std::vector<double>& y, int dims,
                   std::array<double, 3>& coef, double& r2) {
  const std::size_t n = y.size();
  if (n < static_cast<std::size_t>(dims + 1)) return false;
  const int m = dims + 1;
  double a[3][4] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const double row[3] = {1.0, x[i][0], x[i][1]};
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < m; ++c) a[r][c] += row[r] * row[c];
      a[r][m] += row[r] * y[i];
    }
  }
  for (int col = 0; col < m; ++col) {  // Gauss-Jordan with partial pivoting
    int pivot = col;
    for (int r = col + 1; r < m; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    if (std::abs(a[pivot][col]) < 1e-9 * static_cast<double>(n)) return false;
    for (int c = 0; c <= m; ++c) std::swap(a[col][c], a[pivot][c]);
    for (int r = 0; r < m; ++r) {
      if (r == col) continue;
      const double f = a[r][col] / a[col][col];
      for (int c = col; c <= m; ++c) a[r][c] -= f * a[col][c];
    }
  }
  coef = {0, 0, 0};
  for (int r = 0; r < m; ++r) coef[static_cast<std::size_t>(r)] = a[r][m] / a[r][r];
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(n);
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double fit = coef[0];
    for (int k = 0; k < dims; ++k) fit += coef[static_cast<std::size_t>(k) + 1] * x[i][static_cast<std::size_t>(k)];
    ss_res += (y[i] - fit) * (y[i] - fit);
    ss_tot += (y[i] - mean) * (y[i] - mean);
  }
  r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  return true;
}

struct GrowthPoint {
  double texels, samples, y;
};

GrowthFit fit_growth(const std::vector<GrowthPoint>& pts) {
  GrowthFit f;
  f.points = pts.size();
  std::vector<double> per_unit;
  std::vector<std::array<double, 2>> x2, x1;
  std::vector<double> ly;
  for (const GrowthPoint& p : pts) {
    if (!(p.y > 0 && p.texels > 0 && p.samples > 0)) continue;
    per_unit.push_back(p.y / (p.texels * p.samples) * 1e9);
    x2.push_back({std::log(p.texels), std::log(p.samples)});
    x1.push_back({std::log(p.texels * p.samples), 0.0});
    ly.push_back(std::log(p.y));
  }
  if (per_unit.empty()) return f;
  std::sort(per_unit.begin(), per_unit.end());
  f.ns_per_unit_min = per_unit.front();
  f.ns_per_unit_max = per_unit.back();
  f.ns_per_unit_median = accuracy::quantile(per_unit, 0.5);  // rank floor(n / 2), as the error medians
  std::array<double, 3> c{};
  double r2 = 0;
  std::vector<std::array<double, 2>> work;
  std::vector<double> y;
  for (const GrowthPoint& p : pts)
    if (p.y > 0 && p.texels > 0 && p.samples > 0) {
      work.push_back({p.texels * p.samples * 1e-9, 0.0});
      y.push_back(p.y);
    }
  if (least_squares(work, y, 1, c, r2)) {
    f.fixed_s = c[0];
    f.ns_per_unit = c[1];
    f.r2_affine = r2;
  }
  if (least_squares(x1, ly, 1, c, r2)) {
    f.exponent_work = c[1];
    f.r2_work = r2;
  }
  if (least_squares(x2, ly, 2, c, r2)) {
    f.exponent_texels = c[1];
    f.exponent_samples = c[2];
    f.r2 = r2;
  } else {
    // One of the two does not vary: its exponent cannot be told apart.
    bool texels_vary = false, samples_vary = false;
    for (const auto& v : x2) {
      texels_vary |= std::abs(v[0] - x2.front()[0]) > 1e-9;
      samples_vary |= std::abs(v[1] - x2.front()[1]) > 1e-9;
    }
    if (texels_vary && f.exponent_work) f.exponent_texels = f.exponent_work;
    if (samples_vary && f.exponent_work) f.exponent_samples = f.exponent_work;
  }
  return f;
}

Knee find_knee(std::vector<std::pair<double, double>> xy, std::vector<std::string> keys) {
  Knee k;
  // Sorted by cost (x), ties by error.
  std::vector<std::size_t> order(xy.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return xy[a].first != xy[b].first ? xy[a].first < xy[b].first : xy[a].second < xy[b].second;
  });
  for (std::size_t i : order) {
    if (!(xy[i].first > 0 && xy[i].second > 0)) continue;
    k.curve.push_back(keys[i]);
    k.x.push_back(xy[i].first);
    k.y.push_back(xy[i].second);
  }
  const std::size_t n = k.curve.size();
  if (n >= 2) {
    std::vector<std::array<double, 2>> lx;
    std::vector<double> ly;
    for (std::size_t i = 0; i < n; ++i) {
      lx.push_back({std::log(k.x[i]), 0.0});
      ly.push_back(std::log(k.y[i]));
    }
    std::array<double, 3> c{};
    double r2 = 0;
    if (least_squares(lx, ly, 1, c, r2)) k.slope = c[1];
  }
  if (n < 3) return k;
  const double lx0 = std::log(k.x.front()), lx1 = std::log(k.x.back());
  const double ly0 = std::log(k.y.front()), ly1 = std::log(k.y.back());
  if (!(lx1 > lx0) || !(ly0 > ly1)) return k;  // no spread, or the error does not fall
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double xn = (std::log(k.x[i]) - lx0) / (lx1 - lx0);
    const double yn = (std::log(k.y[i]) - ly1) / (ly0 - ly1);
    const double d = (1.0 - xn) - yn;  // below the chord from (0, 1) to (1, 0)
    if (d > best) {
      best = d;
      k.index = i;
    }
  }
  k.distance = best;
  k.found = best >= kKneeThreshold;
  return k;
}

}  // namespace

SkyErrors sky_errors(const std::vector<reference::Geometry>& set, const std::vector<reference::SkySample>& reference, const reference::SkySample& noon,
                     const std::vector<RuntimeValue>& values, const std::vector<atmosphere::Rgb>* transmittance_at_float) {
  accuracy::SkyErrorSplits splits(noon.radiance);
  accuracy::ErrorAccumulator at_float;
  for (std::size_t i = 0; i < set.size() && i < values.size(); ++i) {
    splits.add_radiance(set[i], i, values[i].radiance, reference[i].radiance);
    splits.add_transmittance(set[i], i, values[i].transmittance, reference[i].transmittance);
    if (transmittance_at_float && i < transmittance_at_float->size())
      at_float.add(accuracy::transmittance_error(values[i].transmittance, (*transmittance_at_float)[i]), set[i], i);
  }
  return {splits.sun_up().statistics(), splits.all_suns().statistics(), splits.transmittance().statistics(),
          at_float.statistics()};
}

std::string non_finite_note(const SkyErrors& errors) {
  const std::size_t radiance = errors.all_suns.non_finite, transmittance = errors.transmittance.non_finite;
  if (radiance == 0 && transmittance == 0) return "";
  return "NaN or Inf in " + std::to_string(radiance) + " radiance and " + std::to_string(transmittance) +
         " transmittance values (infinite errors)";
}

Analysis analyse(const std::vector<Result>& results) {
  Analysis a;
  for (std::size_t i = 0; i < results.size(); ++i)
    if (results[i].config.id == "default" && results[i].method == "lut") a.default_row = i;

  // The Pareto front of (ns_per_pixel, sun-up p99): cheapest first, each strictly more accurate.
  std::vector<std::size_t> order(results.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    const Result &p = results[x], &q = results[y];
    if (p.ns_per_pixel != q.ns_per_pixel) return p.ns_per_pixel < q.ns_per_pixel;
    return p.errors.sun_up.p99 < q.errors.sun_up.p99;
  });
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> front_xy;
  for (std::size_t i : order)
    if (results[i].errors.sun_up.p99 < best) {
      best = results[i].errors.sun_up.p99;
      a.pareto.push_back(results[i].key());
      front_xy.emplace_back(results[i].ns_per_pixel, best);
    }

  // Dominance of every ray-march row by the table rows.
  std::optional<std::size_t> cheapest, most_accurate;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!is_table(results[i])) continue;
    ++a.table_rows;
    if (!cheapest || results[i].ns_per_pixel < results[*cheapest].ns_per_pixel) cheapest = i;
    if (!most_accurate || results[i].errors.sun_up.p99 < results[*most_accurate].errors.sun_up.p99) most_accurate = i;
  }
  bool any_raymarch = false, all_dominated = true;
  for (const Result& r : results) {
    if (is_table(r)) continue;
    any_raymarch = true;
    Dominance d;
    d.raymarch = r.config.id;
    d.raymarch_ns = r.ns_per_pixel;
    d.raymarch_p99 = r.errors.sun_up.p99;
    std::optional<std::size_t> by;
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Result& t = results[i];
      if (!is_table(t) || !(t.ns_per_pixel < r.ns_per_pixel && t.errors.sun_up.p99 < r.errors.sun_up.p99)) continue;
      if (a.default_row && i == *a.default_row) {
        by = i;
        break;
      }
      if (!by || t.errors.sun_up.p99 < results[*by].errors.sun_up.p99) by = i;
    }
    if (by) {
      d.dominated = true;
      d.by = results[*by].key();
      d.by_ns = results[*by].ns_per_pixel;
      d.by_p99 = results[*by].errors.sun_up.p99;
    } else {
      all_dominated = false;
    }
    if (cheapest) d.cheapest_table = results[*cheapest].key();
    if (most_accurate) d.best_table = results[*most_accurate].key();
    a.dominance.push_back(d);
  }
  a.all_raymarch_dominated = any_raymarch && all_dominated && a.table_rows > 0;

  // Growth: one point per table configuration (its hardware-filtering row).
  std::vector<GrowthPoint> scattering, transmittance, wall;
  a.bytes_linear = true;
  for (const Result& r : results) {
    if (!is_table(r) || r.method != "lut") continue;
    const double st = static_cast<double>(r.scattering_texels), tt = static_cast<double>(r.transmittance_texels);
    scattering.push_back({st, static_cast<double>(r.config.bake.scattering_samples), r.bake_scattering_kernel_s});
    transmittance.push_back({tt, static_cast<double>(r.config.bake.transmittance_samples), r.bake_transmittance_kernel_s});
    wall.push_back({st, static_cast<double>(r.config.bake.scattering_samples), r.bake_wall_s});
    const std::uint64_t per_s = r.config.bake.scattering_precision == lut_formats::Precision::float16 ? 12 : 24;
    if (r.table_bytes != 12 * r.transmittance_texels + per_s * r.scattering_texels) a.bytes_linear = false;
  }
  if (a.table_rows == 0) a.bytes_linear = false;
  a.scattering_kernel = fit_growth(scattering);
  a.transmittance_kernel = fit_growth(transmittance);
  a.bake_wall = fit_growth(wall);

  // Knees.
  std::vector<std::pair<double, double>> size_xy, samples_xy, rm_xy;
  std::vector<std::string> size_keys, samples_keys, rm_keys;
  for (const Result& r : results) {
    const std::string& f = r.config.family;
    if (r.method == "lut" && (f == kFamilyScatteringScale || f == kFamilyDefault)) {
      size_xy.emplace_back(static_cast<double>(r.table_bytes), r.errors.sun_up.p99);
      size_keys.push_back(r.key());
    }
    if (r.method == "lut" && (f == kFamilySamples || f == kFamilyDefault)) {
      samples_xy.emplace_back(static_cast<double>(r.config.bake.scattering_samples), r.errors.sun_up.p99);
      samples_keys.push_back(r.key());
    }
    if (!is_table(r)) {
      rm_xy.emplace_back(r.ns_per_pixel, r.errors.sun_up.p99);
      rm_keys.push_back(r.key());
    }
  }
  a.size_knee = find_knee(size_xy, size_keys);
  a.samples_knee = find_knee(samples_xy, samples_keys);
  a.raymarch_knee = find_knee(rm_xy, rm_keys);
  a.front_knee = find_knee(front_xy, a.pareto);
  return a;
}

}  // namespace skylut::bench
