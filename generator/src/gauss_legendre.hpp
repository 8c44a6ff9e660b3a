// Gauss-Legendre rule and its cumulative integration matrix, computed in double on the host
// and handed to the kernels (no quadrature constants are typed into kernel source).
#pragma once

#include <vector>

namespace skylut::generator::detail {

struct GaussLegendre {
  std::vector<double> nodes;    // on [-1, 1], ascending
  std::vector<double> weights;
  // cumulative[i * n + m] = integral over [-1, nodes[i]] of the m-th Lagrange basis polynomial
  // of the nodes: sum_m cumulative[i][m] f(x_m) integrates f's interpolant from -1 to x_i.
  std::vector<double> cumulative;
};

GaussLegendre gauss_legendre(int n);

}  // namespace skylut::generator::detail
