#include "skylut/accuracy/splits.hpp"

namespace skylut::accuracy {

atmosphere::Rgb noon_floor(const atmosphere::Rgb& noon_radiance) {
  return {kFloorOfNoon * noon_radiance[0], kFloorOfNoon * noon_radiance[1], kFloorOfNoon * noon_radiance[2]};
}

bool is_sun_up(const reference::Geometry& g) { return g.sun_zenith_deg <= kSunUpMaxSunZenithDeg; }

bool is_twilight(const reference::Geometry& g) {
  return g.sun_zenith_deg >= kTwilightMinSunZenithDeg && g.sun_zenith_deg <= kTwilightMaxSunZenithDeg;
}

GeometryError transmittance_error(const atmosphere::Rgb& got, const atmosphere::Rgb& want) {
  GeometryError e;
  for (std::size_t c = 0; c < 3; ++c) e.add_channel(got[c], want[c], 0.0);
  return e;
}

std::optional<GeometryError> sun_up_error(const reference::Geometry& g, const atmosphere::Rgb& got, const atmosphere::Rgb& want) {
  GeometryError e;
  bool counted = false;
  for (std::size_t c = 0; c < 3; ++c) {
    if (!is_finite(got[c]) || !is_finite(want[c]) || want[c] > 0.0) {
      counted = true;
      e.add_channel(got[c], want[c], 0.0);
    }
  }
  if (!is_sun_up(g) || !counted) return std::nullopt;
  return e;
}

GeometryError floored_error(const atmosphere::Rgb& got, const atmosphere::Rgb& want, const atmosphere::Rgb& floor) {
  GeometryError e;
  for (std::size_t c = 0; c < 3; ++c) e.add_channel(got[c], want[c], floor[c]);
  return e;
}

SkyErrorSplits::SkyErrorSplits(const atmosphere::Rgb& noon_radiance) : floor_(noon_floor(noon_radiance)) {}

void SkyErrorSplits::add_transmittance(const reference::Geometry& g, std::size_t index, const atmosphere::Rgb& got, const atmosphere::Rgb& want) {
  transmittance_.add(transmittance_error(got, want), g, index);
}

void SkyErrorSplits::add_radiance(const reference::Geometry& g, std::size_t index, const atmosphere::Rgb& got, const atmosphere::Rgb& want) {
  if (const auto e = sun_up_error(g, got, want)) sun_up_.add(*e, g, index);
  const GeometryError floored = floored_error(got, want, floor_);
  all_suns_.add(floored, g, index);
  if (is_twilight(g)) twilight_.add(floored, g, index);
}

}  // namespace skylut::accuracy
