// `skylut geometry-set`: the fixed geometry set the accuracy and speed figures are measured
// over, as a CSV that `skylut eval --input` reads back.
#include <cstdio>
#include <ostream>

#include "skylut/cli/cli_commands.hpp"
#include "skylut/reference/geometry_set.hpp"

namespace skylut::cli {

void run_geometry_set(const GeometrySetOptions& options, std::ostream& out) {
  const atmosphere::Atmosphere atmosphere = load_atmosphere(options.atmosphere);
  if (options.count == 0) throw InputError("--count = 0; allowed: >= 1");
  if (!(options.max_sun_zenith_deg >= 0.0 && options.max_sun_zenith_deg <= 180.0))
    throw InputError("--max-sun-zenith = " + std::to_string(options.max_sun_zenith_deg) +
                     " is out of range; allowed: 0 <= value <= 180");
  const auto set = reference::accuracy_geometry_set(atmosphere.bottom_radius_m, atmosphere.thickness_m(),
                                         options.count, options.max_sun_zenith_deg,
                                         options.seed);
  std::string text = "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n";
  char line[160];
  for (const reference::Geometry& g : set) {
    // %.17g: the CSV round-trips to the identical doubles.
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", g.altitude_m,
                  g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    text += line;
  }
  out << text << std::flush;
}

}  // namespace skylut::cli
