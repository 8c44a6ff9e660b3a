// The statistics every accuracy figure is split into (docs/accuracy.md "How it is measured"),
// each with its floor: transmittance (every geometry, no floor), radiance with the sun up (no
// floor), radiance for all suns and radiance at twilight (both relative to
// max(reference, 1e-4 x the noon zenith radiance) per channel).
#pragma once

#include <cstddef>
#include <optional>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/relative_error.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::accuracy {

// The floor of the all-suns and twilight statistics, as a fraction of the reference's noon
// zenith radiance (ground, view and sun at the zenith) per channel: the dark twilight sky then
// counts by its absolute error, not by a relative error of a value near 0.
inline constexpr double kFloorOfNoon = 1e-4;
// Sun up: the sun at or above the horizon, sun zenith <= 90 deg.
inline constexpr double kSunUpMaxSunZenithDeg = 90.0;
// Twilight: sun zeniths 85 to 100 deg, both included: the sun from 5 deg above to 10 deg below
// the horizon, where the sky is dark and the floor decides the error.
inline constexpr double kTwilightMinSunZenithDeg = 85.0;
inline constexpr double kTwilightMaxSunZenithDeg = 100.0;

// kFloorOfNoon x noon_radiance, per channel (radiance unit of the reference).
atmosphere::Rgb noon_floor(const atmosphere::Rgb& noon_radiance);

bool is_sun_up(const reference::Geometry& g);    // sun zenith <= 90 deg
bool is_twilight(const reference::Geometry& g);  // sun zenith in [85, 100] deg

// Transmittance (dimensionless): max over channels of relative_error with no floor.
GeometryError transmittance_error(const atmosphere::Rgb& got, const atmosphere::Rgb& want);
// Radiance with the sun up: the channels whose reference is above 0, with no floor; nullopt
// when the sun is below the horizon or no channel is lit. A channel with a NaN or Inf value
// counts (as +inf) whatever its reference, so a sun-up geometry never drops it.
std::optional<GeometryError> sun_up_error(const reference::Geometry& g, const atmosphere::Rgb& got, const atmosphere::Rgb& want);
// Radiance relative to max(|want|, floor) per channel: the all-suns and twilight error.
GeometryError floored_error(const atmosphere::Rgb& got, const atmosphere::Rgb& want, const atmosphere::Rgb& floor);

// The four statistics of one set of runtime values, geometry by geometry.
class SkyErrorSplits {
 public:
  // noon_radiance: the reference's noon zenith radiance, for the floor.
  explicit SkyErrorSplits(const atmosphere::Rgb& noon_radiance);

  // `index`: the geometry's place in the caller's set (ErrorStatistics::max_index, worst()).
  void add_transmittance(const reference::Geometry& g, std::size_t index, const atmosphere::Rgb& got, const atmosphere::Rgb& want);
  void add_radiance(const reference::Geometry& g, std::size_t index, const atmosphere::Rgb& got, const atmosphere::Rgb& want);

  const atmosphere::Rgb& floor() const { return floor_; }
  const ErrorAccumulator& transmittance() const { return transmittance_; }
  const ErrorAccumulator& sun_up() const { return sun_up_; }
  const ErrorAccumulator& all_suns() const { return all_suns_; }
  const ErrorAccumulator& twilight() const { return twilight_; }

 private:
  atmosphere::Rgb floor_;
  ErrorAccumulator transmittance_, sun_up_, all_suns_, twilight_;
};

}  // namespace skylut::accuracy
