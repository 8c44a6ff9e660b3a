// `skylut geometry-set`: the fixed geometry sets the accuracy and speed figures are measured
// over (uniform, or focused on twilight or the horizon), as a CSV that `skylut eval --input`
// reads back.
#include <cstdio>
#include <optional>
#include <ostream>

#include "option_range.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/reference/geometry_set.hpp"

namespace skylut::cli {

void run_geometry_set(const GeometrySetOptions& options, std::ostream& out) {
  const atmosphere::Atmosphere atmosphere = load_atmosphere(options.atmosphere);
  if (options.count == 0) reject_value("--count", "0", "must be at least 1");
  require_in("--max-sun-zenith", options.max_sun_zenith_deg, 0.0, 180.0);
  const std::optional<reference::GeometryFocus> focus = reference::parse_geometry_focus(options.focus);
  if (!focus) reject_value("--focus", options.focus, "allowed: uniform, twilight, horizon");
  const auto set = reference::focus_geometry_set(*focus, atmosphere.bottom_radius_m, 0.0,
                                                 atmosphere.thickness_m(), 0.0,
                                                 options.max_sun_zenith_deg, options.count,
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
