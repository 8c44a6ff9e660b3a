// The viewer's parameter table (viewer_params.hpp): ranges are the panel's (what a slider
// spans); the rules of what is valid stay validate_atmosphere's alone.
#include "skylut/viewer/viewer_params.hpp"

#include "skylut/scene_profiles/scene_profile.hpp"

#include <algorithm>
#include <cmath>

#include "skylut/viewer/viewer.hpp"

namespace skylut::viewer {
namespace {

// Slider ranges: wide enough for Earth, Mars-like and Smutny 2021's exaggerated planets (the
// seed preset uses km-scaled coefficients 1e3 larger), narrow enough that a drag stays useful.
constexpr double kRadiusMin = 1e5, kRadiusMax = 1e8;          // m: small moon .. gas giant
constexpr double kCoefficientMin = 1e-8, kCoefficientMax = 1e-2;  // 1/m
constexpr double kScaleHeightMin = 10.0, kScaleHeightMax = 1e5;   // m

const char* kChannel[3] = {"r", "g", "b"};
const char* kChannelName[3] = {"red", "green", "blue"};

// A non-capturing lambda per field and channel, so the table holds plain function pointers.
template <int C>
AtmosphereParameter irradiance() {
  return {std::string("solar_irradiance.") + kChannel[C], "sun",
          std::string("Solar irradiance (") + kChannelName[C] + ")",
          std::string("Sunlight at the top of the atmosphere, ") + kChannelName[C] +
              " channel, in any unit E: the sky's radiance comes out in E per steradian, so "
              "this scales that channel of the whole sky and the sun disc (Smutny 2021's I_sun = "
              "20). Applied at render time: no re-bake.",
          0.0, 100.0, false, false,
          [](const atmosphere::Atmosphere& a) { return a.solar_irradiance[C]; },
          [](atmosphere::Atmosphere& a, double v) { a.solar_irradiance[C] = v; }};
}

template <int C>
AtmosphereParameter rayleigh_scattering() {
  return {std::string("rayleigh.scattering_per_m.") + kChannel[C], "rayleigh",
          std::string("Rayleigh scattering (") + kChannelName[C] + ")",
          std::string("Rayleigh scattering coefficient at the ground, ") + kChannelName[C] +
              " channel, 1/m. Air molecules scatter as 1/lambda^4: blue (Earth 33.1e-6) "
              "more than green (13.6e-6) and red (5.8e-6), which makes the sky blue and the "
              "sunset red. Larger: a deeper, hazier sky of that colour. The extinction moves "
              "with it (its absorption part is kept).",
          kCoefficientMin, kCoefficientMax, true, true,
          [](const atmosphere::Atmosphere& a) { return a.rayleigh.scattering_per_m[C]; },
          [](atmosphere::Atmosphere& a, double v) {
            const double absorption = a.rayleigh.extinction_per_m[C] - a.rayleigh.scattering_per_m[C];
            a.rayleigh.scattering_per_m[C] = v;
            a.rayleigh.extinction_per_m[C] = v + absorption;
          }};
}

template <int C>
AtmosphereParameter mie_scattering() {
  return {std::string("mie.scattering_per_m.") + kChannel[C], "mie",
          std::string("Mie scattering (") + kChannelName[C] + ")",
          std::string("Mie (aerosol: haze, dust, droplets) scattering coefficient at the "
                      "ground, ") + kChannelName[C] +
              " channel, 1/m (Earth 4.0e-6, about the same for every colour). Larger: a "
              "whiter, brighter halo around the sun and a hazier horizon. Must not exceed the "
              "Mie extinction.",
          kCoefficientMin, kCoefficientMax, true, true,
          [](const atmosphere::Atmosphere& a) { return a.mie.scattering_per_m[C]; },
          [](atmosphere::Atmosphere& a, double v) { a.mie.scattering_per_m[C] = v; }};
}

template <int C>
AtmosphereParameter mie_extinction() {
  return {std::string("mie.extinction_per_m.") + kChannel[C], "mie",
          std::string("Mie extinction (") + kChannelName[C] + ")",
          std::string("Mie extinction = scattering + absorption at the ground, ") +
              kChannelName[C] +
              " channel, 1/m (Earth 4.44e-6; Smutny 2021: 1.1 x scattering). Above the "
              "scattering, the aerosol absorbs: a darker, browner sky near the horizon. "
              "Below the scattering is refused (absorption cannot be negative).",
          kCoefficientMin, kCoefficientMax, true, true,
          [](const atmosphere::Atmosphere& a) { return a.mie.extinction_per_m[C]; },
          [](atmosphere::Atmosphere& a, double v) { a.mie.extinction_per_m[C] = v; }};
}

std::vector<AtmosphereParameter> make_table() {
  std::vector<AtmosphereParameter> t;
  t.push_back({"bottom_radius_m", "planet", "Planet radius",
               "Radius of the ground sphere, m (Earth 6,360 km). A smaller planet curves "
               "faster: the horizon drops and sunsets are shorter. Must stay below the "
               "atmosphere's top radius.",
               kRadiusMin, kRadiusMax, true, true,
               [](const atmosphere::Atmosphere& a) { return a.bottom_radius_m; },
               [](atmosphere::Atmosphere& a, double v) { a.bottom_radius_m = v; }});
  t.push_back({"top_radius_m", "planet", "Atmosphere top radius",
               "Radius of the atmosphere's outer edge, m (Earth 6,460 km: 100 km of air). "
               "Nothing scatters above it; the view from space sees it as the blue rim. Must "
               "be larger than the planet radius.",
               kRadiusMin, kRadiusMax, true, true,
               [](const atmosphere::Atmosphere& a) { return a.top_radius_m; },
               [](atmosphere::Atmosphere& a, double v) { a.top_radius_m = v; }});
  t.push_back(irradiance<0>());
  t.push_back(irradiance<1>());
  t.push_back(irradiance<2>());
  t.push_back(rayleigh_scattering<0>());
  t.push_back(rayleigh_scattering<1>());
  t.push_back(rayleigh_scattering<2>());
  t.push_back({"rayleigh.scale_height_m", "rayleigh", "Rayleigh scale height",
               "Height over which the air's density falls by e, m (Earth 8,000 m). Smaller: "
               "the air hugs the ground, the zenith darkens and the horizon band narrows; "
               "larger: a thicker, brighter sky. Unused by a constant density.",
               kScaleHeightMin, kScaleHeightMax, true, true,
               [](const atmosphere::Atmosphere& a) { return a.rayleigh.density.scale_height_m; },
               [](atmosphere::Atmosphere& a, double v) { a.rayleigh.density.scale_height_m = v; }});
  t.push_back(mie_scattering<0>());
  t.push_back(mie_scattering<1>());
  t.push_back(mie_scattering<2>());
  t.push_back(mie_extinction<0>());
  t.push_back(mie_extinction<1>());
  t.push_back(mie_extinction<2>());
  t.push_back({"mie.scale_height_m", "mie", "Mie scale height",
               "Height over which the aerosol's density falls by e, m (Earth 1,200 m: haze "
               "stays low). Larger: haze higher up, a whiter sky overhead.",
               kScaleHeightMin, kScaleHeightMax, true, true,
               [](const atmosphere::Atmosphere& a) { return a.mie.density.scale_height_m; },
               [](atmosphere::Atmosphere& a, double v) { a.mie.density.scale_height_m = v; }});
  t.push_back({"mie.phase.g", "mie", "Mie asymmetry g",
               "How much aerosol light goes forward, -1 < g < 1 (Earth 0.8, Smutny 2021: 0.888): "
               "near 1 a small, bright halo around the sun; 0 scatters evenly; negative "
               "backwards. Applied at render time: no re-bake.",
               -0.999, 0.999, false, false,
               [](const atmosphere::Atmosphere& a) { return a.mie_phase.g; },
               [](atmosphere::Atmosphere& a, double v) { a.mie_phase.g = v; }});
  return t;
}

bool needs_mie(std::string_view id) { return id.rfind("mie.", 0) == 0; }
bool needs_rayleigh(std::string_view id) { return id.rfind("rayleigh.", 0) == 0; }

}  // namespace

const std::vector<AtmosphereParameter>& atmosphere_parameters() {
  static const std::vector<AtmosphereParameter> table = make_table();
  return table;
}

const AtmosphereParameter* find_atmosphere_parameter(std::string_view id) {
  for (const auto& p : atmosphere_parameters())
    if (p.id == id) return &p;
  return nullptr;
}

const std::vector<std::string>& parameter_groups() {
  static const std::vector<std::string> groups = {"planet", "sun", "rayleigh", "mie"};
  return groups;
}

EditResult validate_edit(const atmosphere::Atmosphere& before, const atmosphere::Atmosphere& after) {
  EditResult r;
  try {
    atmosphere::validate_atmosphere(after, "edit");
  } catch (const atmosphere::AtmosphereError& e) {
    r.message = std::string("refused: ") + e.what();
    return r;
  }
  r.accepted = true;
  // A re-bake unless only render-time values changed (E, Mie g and phase model).
  atmosphere::Atmosphere a = before, b = after;
  a.solar_irradiance = b.solar_irradiance = atmosphere::Rgb{};
  a.mie_phase = b.mie_phase = atmosphere::MiePhase{};
  a.name = b.name;
  a.description = b.description;
  r.rebake = !(a == b);
  return r;
}

EditResult apply_parameter(atmosphere::Atmosphere& atmosphere, std::string_view id, double value) {
  const AtmosphereParameter* p = find_atmosphere_parameter(id);
  if (!p) {
    EditResult r;
    r.message = "refused: " + std::string(id) + " is not an atmosphere parameter";
    return r;
  }
  if ((needs_mie(id) && !atmosphere.mie.present) || (needs_rayleigh(id) && !atmosphere.rayleigh.present)) {
    EditResult r;
    r.message = "refused: " + std::string(id) + ": the atmosphere has no " +
                (needs_mie(id) ? "mie" : "rayleigh") + " component (add it to the JSON file)";
    return r;
  }
  atmosphere::Atmosphere edited = atmosphere;
  p->set(edited, value);
  EditResult r = validate_edit(atmosphere, edited);
  if (r.accepted) atmosphere = edited;
  return r;
}

EditResult reset_group(atmosphere::Atmosphere& atmosphere, const atmosphere::Atmosphere& defaults, std::string_view group) {
  if (std::find(parameter_groups().begin(), parameter_groups().end(), group) == parameter_groups().end())
    throw ViewerInputError("unknown parameter group '" + std::string(group) +
                           "'; known: planet, sun, rayleigh, mie");
  atmosphere::Atmosphere edited = atmosphere;
  if (group == "planet") {
    edited.bottom_radius_m = defaults.bottom_radius_m;
    edited.top_radius_m = defaults.top_radius_m;
  } else if (group == "sun") {
    edited.solar_irradiance = defaults.solar_irradiance;
  } else if (group == "rayleigh") {
    edited.rayleigh = defaults.rayleigh;
  } else {
    edited.mie = defaults.mie;
    edited.mie_phase = defaults.mie_phase;
  }
  EditResult r = validate_edit(atmosphere, edited);
  if (r.accepted) atmosphere = edited;
  return r;
}

const std::vector<ViewParameter>& view_parameters() {
  static const std::vector<ViewParameter> table = {
      {"sun.elevation_deg", "Sun elevation above the horizon, degrees (negative: below it)", -90, 90},
      {"sun.azimuth_deg", "Sun azimuth, compass degrees (0 north, 90 east)", -360, 360},
      {"sun.animate", "1: animate the sun from sunrise to sunset, 0: stop", 0, 1},
      {"sun.animation_speed", "Sun animation speed, degrees of elevation per second", 0, 90},
      {"exposure.ev", "Exposure, EV (each +1 doubles the displayed radiance)", -16, 16},
      {"camera.altitude_m", "Camera altitude above the ground, m", 1, 1e9},
      {"camera.yaw_deg", "Camera view azimuth, compass degrees", -360, 360},
      {"camera.pitch_deg", "Camera view elevation, degrees", -90, 90},
      {"camera.speed_m_per_s", "WASD speed, m/s", 0.1, 1e7},
      {"camera.fov_deg", "Horizontal field of view, degrees", 5, 150},
      {"view.mode", "0 tables, 1 ray-march, 2 error view (tables against the ray-march), 3 sky-view texture", 0, 3},
      {"raymarch.view_steps", "Ray-march steps along the view ray (Smutny 2021: 16)", 1, 512},
      {"raymarch.light_steps", "Ray-march steps towards the sun (Smutny 2021: 8)", 1, 256},
      {"ui.visible", "1 show the panels, 0 hide them", 0, 1},
  };
  return table;
}

const ViewParameter* find_view_parameter(std::string_view id) {
  for (const auto& p : view_parameters())
    if (p.id == id) return &p;
  return nullptr;
}

const std::vector<std::string>& render_mode_names() {
  static const std::vector<std::string> names = {"lut", "raymarch", "error", "skyview"};
  return names;
}

std::optional<int> render_mode_index(std::string_view name) {
  const auto& n = render_mode_names();
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i] == name) return static_cast<int>(i);
  return std::nullopt;
}

std::vector<std::string> scene_profile_names() {
  // The built-in scene profiles that bake a sky (docs/profiles.md); "transmittance-only" has
  // nothing to draw.
  std::vector<std::string> names;
  for (const auto& n : scene_profiles::builtin_profile_names())
    if (n != "transmittance-only") names.push_back(n);
  return names;
}

}  // namespace skylut::viewer
