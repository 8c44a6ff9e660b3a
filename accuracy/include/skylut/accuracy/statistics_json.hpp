// The JSON form of one statistics block, as `skylut accuracy --json` prints it (docs/cli.md):
// count, median, p99, max, max_at {altitude_m, view_zenith_deg, sun_zenith_deg, azimuth_deg},
// non_finite. JSON has no infinity: a non-finite median, p99 or max is written as null, and
// non_finite says how many geometries made it so.
#pragma once

#include <nlohmann/json.hpp>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::accuracy {

// {"altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg"}: m and degrees.
nlohmann::ordered_json geometry_json(const reference::Geometry& g);
// x, or null when x is NaN or Inf.
nlohmann::ordered_json number_or_null(double x);
nlohmann::ordered_json statistics_json(const ErrorStatistics& s);

}  // namespace skylut::accuracy
