#include "skylut/accuracy/statistics_json.hpp"

#include "skylut/accuracy/relative_error.hpp"

namespace skylut::accuracy {

nlohmann::ordered_json geometry_json(const reference::Geometry& g) {
  return {{"altitude_m", g.altitude_m},
          {"view_zenith_deg", g.view_zenith_deg},
          {"sun_zenith_deg", g.sun_zenith_deg},
          {"azimuth_deg", g.azimuth_deg}};
}

nlohmann::ordered_json number_or_null(double x) {
  return is_finite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json statistics_json(const ErrorStatistics& s) {
  nlohmann::ordered_json j;
  j["count"] = s.count;
  j["median"] = number_or_null(s.median);
  j["p99"] = number_or_null(s.p99);
  j["max"] = number_or_null(s.max);
  j["max_at"] = geometry_json(s.max_at);
  j["non_finite"] = s.non_finite;
  return j;
}

}  // namespace skylut::accuracy
