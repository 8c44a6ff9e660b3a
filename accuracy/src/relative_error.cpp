#include "skylut/accuracy/relative_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skylut::accuracy {

bool is_finite(double x) { return std::isfinite(x); }

double relative_error(double got, double want, double floor) {
  if (!is_finite(got) || !is_finite(want) || !is_finite(floor)) return std::numeric_limits<double>::infinity();
  const double scale = std::max(std::abs(want), floor);
  if (scale == 0.0) return got == 0.0 ? 0.0 : 1.0;
  return std::abs(got - want) / scale;
}

void GeometryError::add_channel(double got, double want, double floor) {
  if (!is_finite(got) || !is_finite(want) || !is_finite(floor)) non_finite = true;
  error = std::max(error, relative_error(got, want, floor));
}

}  // namespace skylut::accuracy
