// Scene profiles (docs/profiles.md): what a scene needs from the tables, so that it pays only
// for that in bake time, bytes and shader cost. A profile restricts the scattering table's
// camera-altitude and sun-zenith axes to ranges (or one value, which removes the axis), drops
// scattering components or whole tables, and chooses the precision and the table sizes. The
// transmittance table always covers the whole atmosphere (aerial perspective and sunlight
// look it up at any point of a ray).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::scene_profiles {

// A profile that contradicts itself or its atmosphere, or malformed profile JSON. The message
// names the profile (or file), the field, the value and the allowed range.
class ProfileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A closed range; min == max is one value (a fixed axis, one texel).
struct Range {
  double min = 0.0;
  double max = 0.0;
  bool fixed() const { return min == max; }
};

struct SceneProfile {
  std::string name = "full";
  std::string description;
  // Camera altitudes above the ground, m; nullopt: [0, the top of the atmosphere].
  std::optional<Range> altitude_m;
  // Sun zenith angles, deg, in [0, 180]; the default holds every sun.
  Range sun_zenith_deg{0.0, 180.0};
  bool rayleigh = true;  // scattering components baked (extinction always uses the whole
  bool mie = true;       // atmosphere: a component left out is not seen, but still dims)
  bool transmittance = true;
  bool scattering = true;
  lut_formats::Precision scattering_precision = lut_formats::Precision::float32;
  // false: the runtime may compile out the camera-above-the-top path (SKYLUT_CAMERA_INSIDE).
  bool camera_leaves_atmosphere = true;
  // Table sizes; 0: the generator's default (a fixed axis is always 1).
  int transmittance_size_mu = 0, transmittance_size_r = 0;
  int scattering_size_r = 0, scattering_size_mu = 0, scattering_size_mu_s = 0, scattering_size_nu = 0;

  // The altitude range against an atmosphere ([0, H] when not restricted).
  Range altitudes(const atmosphere::Atmosphere& atmosphere) const;
  // Whether the scattering table's domain is everything (the full table).
  bool full_domain(const atmosphere::Atmosphere& atmosphere) const;
};

// Built-in profiles: "full" (the default tables), "ground" (0-2 km), "flight" (0-15 km),
// "space" (everything, camera anywhere), "static-noon" (one altitude, one sun), "no-mie",
// "transmittance-only".
std::vector<std::string> builtin_profile_names();
SceneProfile builtin_profile(std::string_view name);  // throws ProfileError for an unknown name

// JSON (docs/profiles.md). `source` names the text in messages. Parsing checks types and
// ranges of each field; validate_profile checks it against an atmosphere.
SceneProfile parse_profile_json(std::string_view json_text, std::string_view source);
std::string profile_to_json(const SceneProfile& profile);  // canonical, round-trips
// A file path or a built-in name.
SceneProfile load_profile(const std::string& name_or_path);

// Throws ProfileError when the profile contradicts itself or the atmosphere: an empty or
// inverted range, an altitude outside [0, H], a sun zenith outside [0, 180], no component or
// no table, a camera that may leave the atmosphere with a table that stops below the top, half
// precision of transmittance, a size of a fixed axis other than 1, and suns below the horizon
// (zenith > 90 deg) with an altitude range that stops below the top: the lit part of a
// twilight ray starts at the shadow's exit, which can be at any altitude up to the top.
void validate_profile(const SceneProfile& profile, const atmosphere::Atmosphere& atmosphere);

}  // namespace skylut::scene_profiles
