// `skylut geometry-set`: the fixed geometry set the accuracy and speed figures are measured
// over, as a CSV that `skylut eval --input` reads back.
#include <cstdio>
#include <ostream>

#include "option_range.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/reference/geometry_set.hpp"

namespace skylut::cli {

void run_geometry_set(const GeometrySetOptions& options, std::ostream& out) {
  const atmosphere::Atmosphere atmosphere = load_atmosphere(options.atmosphere);
  if (options.count == 0) reject_value("--count", "0", "must be at least 1");
  require_in("--max-sun-zenith", options.max_sun_zenith_deg, 0.0, 180.0);
  const auto set = reference::accuracy_geometry_set(atmosphere.bottom_radius_m, atmosphere.thickness_m(),
                                         options.count, options.max_sun_zenith_deg,
                                         options.seed);
  out << "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n";
  char line[160];
  for (const reference::Geometry& g : set) {  // streamed: 10^7 rows are 800 MB of text
    // %.17g: the CSV round-trips to the identical doubles.
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", g.altitude_m,
                  g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    out << line;
  }
  out << std::flush;
}

}  // namespace skylut::cli
