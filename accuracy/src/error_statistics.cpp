#include "skylut/accuracy/error_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skylut::accuracy {

std::size_t quantile_rank(std::size_t n, double q) {
  const double rank = std::floor(q * static_cast<double>(n));
  return std::min(n - 1, static_cast<std::size_t>(std::max(rank, 0.0)));
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(quantile_rank(values.size(), q));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

void ErrorAccumulator::add(const GeometryError& e, const reference::Geometry& geometry, std::size_t index) {
  const bool non_finite = e.non_finite || !std::isfinite(e.error);
  const double error = non_finite ? std::numeric_limits<double>::infinity() : e.error;
  if (non_finite) ++non_finite_;
  entries_.push_back({error, index});
  if (error > max_) {  // strict: the first geometry with the largest error is the one reported
    max_ = error;
    max_index_ = index;
    max_at_ = geometry;
  }
}

ErrorStatistics ErrorAccumulator::statistics() const {
  ErrorStatistics s;
  s.count = entries_.size();
  s.non_finite = non_finite_;
  if (entries_.empty()) return s;
  std::vector<double> errors;
  errors.reserve(entries_.size());
  for (const RankedError& r : entries_) errors.push_back(r.error);
  // Two selections on one copy: the second still finds its rank's value (nth_element's
  // result does not depend on the order it starts from).
  const auto median_rank = static_cast<std::ptrdiff_t>(quantile_rank(errors.size(), 0.5));
  std::nth_element(errors.begin(), errors.begin() + median_rank, errors.end());
  s.median = errors[static_cast<std::size_t>(median_rank)];
  const auto p99_rank = static_cast<std::ptrdiff_t>(quantile_rank(errors.size(), 0.99));
  std::nth_element(errors.begin(), errors.begin() + p99_rank, errors.end());
  s.p99 = errors[static_cast<std::size_t>(p99_rank)];
  s.max = std::max(max_, 0.0);
  s.max_index = max_index_;
  s.max_at = max_at_;
  return s;
}

std::vector<RankedError> ErrorAccumulator::worst(std::size_t n) const {
  std::vector<RankedError> ranked = entries_;
  n = std::min(n, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(n), ranked.end(),
                    [](const RankedError& a, const RankedError& b) {
                      return a.error != b.error ? a.error > b.error : a.index < b.index;
                    });
  ranked.resize(n);
  return ranked;
}

}  // namespace skylut::accuracy
