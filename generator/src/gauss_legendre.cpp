#include "gauss_legendre.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace skylut::generator::detail {
namespace {
// P_n(x) and P_n'(x) by the three-term recurrence.
void legendre(int n, double x, double& p, double& dp) {
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  p = n == 0 ? 1.0 : p1;
  dp = n * (x * p1 - p0) / (x * x - 1.0);
}
}  // namespace

GaussLegendre gauss_legendre(int n) {
  if (n < 1) throw std::invalid_argument("gauss_legendre: n must be >= 1");
  GaussLegendre g;
  g.nodes.resize(n);
  g.weights.resize(n);
  for (int i = 0; i < n; ++i) {
    // Newton from the Chebyshev-like guess (Abramowitz & Stegun 25.4.29 / Numerical Recipes).
    double x = -std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double p = 0.0, dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      legendre(n, x, p, dp);
      const double dx = p / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    legendre(n, x, p, dp);
    g.nodes[i] = x;
    g.weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  // The n-point rule integrates the degree n-1 Lagrange polynomials exactly on any interval.
  g.cumulative.assign(static_cast<std::size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double half = 0.5 * (g.nodes[i] + 1.0);
    for (int m = 0; m < n; ++m) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) {
        const double y = -1.0 + half * (g.nodes[k] + 1.0);
        double l = 1.0;
        for (int j = 0; j < n; ++j)
          if (j != m) l *= (y - g.nodes[j]) / (g.nodes[m] - g.nodes[j]);
        sum += g.weights[k] * l;
      }
      g.cumulative[static_cast<std::size_t>(i) * n + m] = half * sum;
    }
  }
  return g;
}

}  // namespace skylut::generator::detail
