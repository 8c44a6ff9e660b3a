// The statistics of a set of per-geometry errors, as every accuracy figure reports them
// (docs/accuracy.md): count, median, p99, max and the geometry of the max, and how many
// geometries held a NaN or Inf.
//
// Quantiles use one rule, nearest rank rounded down: for q in [0, 1] over n values, the value
// of 0-based rank min(n - 1, floor(q n)) in ascending order, i.e. the (floor(q n) + 1)-th
// smallest. That is the classical nearest-rank quantile (the ceil(q n)-th smallest, Hyndman &
// Fan 1996 definition 1) except where q n is a whole number, where it is the next value up:
// the median of an even count is the upper of the two middle values, and p99 of 100 values is
// the largest. `skylut accuracy`, `skylut bench` and `skylut render --compare` each used this
// rule before it lived here, so the published figures are the same.
#pragma once

#include <cstddef>
#include <vector>

#include "skylut/accuracy/relative_error.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::accuracy {

// The 0-based rank min(n - 1, floor(q n)) of the rule above; n >= 1, q in [0, 1].
std::size_t quantile_rank(std::size_t n, double q);
// The value of that rank among `values` (any order); 0 for an empty list. NaN values are not
// ordered: the caller maps them first (ErrorAccumulator stores them as +inf).
double quantile(std::vector<double> values, double q);

struct ErrorStatistics {
  std::size_t count = 0;                // geometries
  double median = 0, p99 = 0, max = 0;  // dimensionless; rank min(n - 1, floor(q n)); 0 when empty
  std::size_t max_index = 0;            // index (as given to add) of the first geometry with the max
  reference::Geometry max_at{};                    // that geometry
  // Geometries whose error is not finite: a NaN or Inf value (got, want or floor), each
  // counted as an error of +inf, so it is the max (and moves median and p99 up).
  std::size_t non_finite = 0;
};

// One error with the index of its geometry in the caller's set.
struct RankedError {
  double error = 0.0;
  std::size_t index = 0;
};

// Collects one error per geometry; the statistics at the end.
class ErrorAccumulator {
 public:
  // `index` names the geometry in the caller's set (for worst() and max_index). An error with
  // e.non_finite, or one that is NaN or Inf, is stored as +inf and counted in non_finite.
  void add(const GeometryError& e, const reference::Geometry& geometry, std::size_t index);
  void reserve(std::size_t n) { entries_.reserve(n); }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }

  ErrorStatistics statistics() const;
  // The n largest errors (fewer if fewer were added), largest first; ties by ascending index.
  std::vector<RankedError> worst(std::size_t n) const;

 private:
  std::vector<RankedError> entries_;
  double max_ = -1.0;  // below every error, so the first add sets it
  std::size_t max_index_ = 0;
  reference::Geometry max_at_{};
  std::size_t non_finite_ = 0;
};

}  // namespace skylut::accuracy
