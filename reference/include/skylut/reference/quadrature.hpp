// Globally adaptive Gauss-Kronrod (7-point Gauss, 15-point Kronrod) quadrature of a vector
// integrand over a union of intervals, with an error estimate per component.
//
// Why this rule: the sky integrands are smooth between their kinks (ground hit, shadow
// boundary, atmosphere entry), where Gauss rules converge spectrally, but exponential density
// profiles vary by ~80 e-folds along a vertical Mie ray, so a fixed rule over the whole ray is
// not enough. The caller passes the kinks as interval ends; inside, the interval with the
// largest error relative to its target is bisected until every component meets
// max(relative * |I_k|, absolute_k) (QUADPACK QAG, Piessens et al. 1983, with the simpler,
// more conservative error estimate |K15 - G7| per interval).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace skylut::reference::quadrature {

template <std::size_t N>
using Vec = std::array<double, N>;

template <std::size_t N>
struct Result {
  Vec<N> value{};
  Vec<N> error{};       // estimated absolute error per component (sum over intervals)
  int intervals = 0;    // leaves of the final partition
  int evaluations = 0;  // integrand calls
  bool converged = true;
};

template <std::size_t N>
struct Tolerance {
  double relative = 1e-6;
  Vec<N> absolute{};     // per component, >= 0 (infinity: component never limits)
  int max_intervals = 1000;
};

namespace detail {
// QUADPACK qk15 abscissae (positive half, descending) and weights.
inline constexpr std::array<double, 8> kKronrodNodes = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
inline constexpr std::array<double, 8> kKronrodWeights = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
// Gauss 7-point weights for the Kronrod nodes 1, 3, 5 and 7 (the Gauss nodes).
inline constexpr std::array<double, 4> kGaussWeights = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

template <std::size_t N>
struct Piece {
  double a, b;
  Vec<N> value, error;
  bool splittable;
};

template <std::size_t N, class F>
Piece<N> gauss_kronrod_15(F& f, double a, double b) {
  const double centre = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  Vec<N> kronrod{}, gauss{};
  auto accumulate = [&](const Vec<N>& y, double wk, double wg) {
    for (std::size_t k = 0; k < N; ++k) {
      kronrod[k] += wk * y[k];
      gauss[k] += wg * y[k];
    }
  };
  accumulate(f(centre), kKronrodWeights[7], kGaussWeights[3]);
  for (int i = 0; i < 7; ++i) {
    const double dx = half * kKronrodNodes[i];
    const double wg = (i % 2 == 1) ? kGaussWeights[i / 2] : 0.0;
    accumulate(f(centre - dx), kKronrodWeights[i], wg);
    accumulate(f(centre + dx), kKronrodWeights[i], wg);
  }
  Piece<N> p{a, b, {}, {}, true};
  for (std::size_t k = 0; k < N; ++k) {
    p.value[k] = kronrod[k] * half;
    p.error[k] = std::abs((kronrod[k] - gauss[k]) * half);
  }
  // An interval a few ulps wide cannot be bisected further: its error stays as it is.
  const double scale = std::max(std::abs(a), std::abs(b));
  p.splittable = (b - a) > 64.0 * std::numeric_limits<double>::epsilon() * scale;
  return p;
}
}  // namespace detail

// Integrates f: double -> Vec<N> over the union of `intervals` (each [a, b], a <= b; the
// integrand is assumed smooth inside each one). Intervals of zero width are ignored.
template <std::size_t N, class F>
Result<N> integrate(F&& f, std::span<const std::pair<double, double>> intervals,
                    const Tolerance<N>& tol) {
  using detail::Piece;
  std::vector<Piece<N>> pieces;
  pieces.reserve(intervals.size() + 16);
  Result<N> result;
  for (const auto& [a, b] : intervals) {
    if (b > a) {
      pieces.push_back(detail::gauss_kronrod_15<N>(f, a, b));
      result.evaluations += 15;
    }
  }

  auto totals = [&](Vec<N>& value, Vec<N>& error) {
    value.fill(0.0);
    error.fill(0.0);
    for (const auto& p : pieces)
      for (std::size_t k = 0; k < N; ++k) {
        value[k] += p.value[k];
        error[k] += p.error[k];
      }
  };

  for (;;) {
    Vec<N> value, error, target;
    totals(value, error);
    bool done = true;
    for (std::size_t k = 0; k < N; ++k) {
      target[k] = std::max(tol.relative * std::abs(value[k]), tol.absolute[k]);
      if (error[k] > target[k]) done = false;
    }
    if (done) break;
    if (static_cast<int>(pieces.size()) >= tol.max_intervals) {
      result.converged = false;
      break;
    }
    // Bisect the piece whose error is largest relative to the component targets.
    std::size_t worst = pieces.size();
    double worst_score = 0.0;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (!pieces[i].splittable) continue;
      double score = 0.0;
      for (std::size_t k = 0; k < N; ++k)
        score = std::max(score, pieces[i].error[k] / std::max(target[k], 1e-300));
      if (score > worst_score) {
        worst_score = score;
        worst = i;
      }
    }
    if (worst == pieces.size()) {  // only unsplittable pieces carry error: roundoff floor
      result.converged = false;
      break;
    }
    const double a = pieces[worst].a, b = pieces[worst].b, m = 0.5 * (a + b);
    pieces[worst] = detail::gauss_kronrod_15<N>(f, a, m);
    pieces.push_back(detail::gauss_kronrod_15<N>(f, m, b));
    result.evaluations += 30;
  }
  totals(result.value, result.error);
  result.intervals = static_cast<int>(pieces.size());
  return result;
}

}  // namespace skylut::reference::quadrature
