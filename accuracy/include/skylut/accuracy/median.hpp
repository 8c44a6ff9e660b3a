// The median of a list of timings (ms, ns per pixel, ...), where the middle of the spread is
// what is wanted: the middle value, or the mean of the two middle values for an even count.
// Error statistics use quantile() of error_statistics.hpp instead (one rank rule for every
// published error figure).
#pragma once

#include <vector>

namespace skylut::accuracy {

// 0 for an empty list.
double median(std::vector<double> values);

}  // namespace skylut::accuracy
