// The viewer's parameter table: every atmosphere parameter the panel shows as a slider (with
// its help tooltip, range and group, whose "Defaults" button restores it), and the view
// parameters (sun, exposure, camera, mode) a script may also set. One table serves the panel,
// the script parser and the tests, so a slider and a script event can never disagree on a
// name or a range.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"

namespace skylut::viewer {

struct AtmosphereParameter {
  std::string id;       // script name, the atmosphere JSON path: "rayleigh.scale_height_m",
                        // vector channels as "rayleigh.scattering_per_m.b"
  std::string group;    // "planet", "sun", "rayleigh", "mie": one "Defaults" button each
  std::string label;    // the slider's label
  std::string help;     // the tooltip: what it does to the sky
  double slider_min = 0, slider_max = 1;  // the slider's range (typed values may leave it;
                                          // validate_atmosphere decides what is allowed)
  bool logarithmic = false;
  // False when only the parameter block changes (solar irradiance, Mie g): the tables hold
  // neither (the phase and E are applied at render time), so no re-bake is needed.
  bool rebake = true;
  double (*get)(const atmosphere::Atmosphere&) = nullptr;
  void (*set)(atmosphere::Atmosphere&, double) = nullptr;
};

const std::vector<AtmosphereParameter>& atmosphere_parameters();
const AtmosphereParameter* find_atmosphere_parameter(std::string_view id);
// "planet", "sun", "rayleigh", "mie", in panel order.
const std::vector<std::string>& parameter_groups();

// What an edit did. On refusal the atmosphere is unchanged and `message` says why (the
// validate_atmosphere message: field, value, allowed range).
struct EditResult {
  bool accepted = false;
  bool rebake = false;
  std::string message;
};

// Sets one parameter and validates the whole atmosphere (validate_atmosphere, the rules of
// the JSON format); a component the atmosphere lacks (no "mie") is refused, not invented.
EditResult apply_parameter(atmosphere::Atmosphere& atmosphere, std::string_view id, double value);
// Checks a whole edited atmosphere (several sliders of a vector at once) the same way.
EditResult validate_edit(const atmosphere::Atmosphere& before, const atmosphere::Atmosphere& after);

// The "Defaults" button of `group`: copies that group's values from `defaults`. Returns what
// apply_parameter would (refused if the result is invalid, e.g. the defaults' top radius
// below the edited bottom radius: then nothing changes). Throws ViewerInputError for an
// unknown group.
EditResult reset_group(atmosphere::Atmosphere& atmosphere, const atmosphere::Atmosphere& defaults, std::string_view group);

// View parameters: not part of the atmosphere, no re-bake; a script sets them like the
// sliders. Ranges are enforced (clamped values would hide a wrong script): out of range is
// refused with a message.
struct ViewParameter {
  std::string id;     // "sun.elevation_deg", ...
  std::string help;
  double min = 0, max = 1;
};
const std::vector<ViewParameter>& view_parameters();
const ViewParameter* find_view_parameter(std::string_view id);

// Render modes: "lut" (table sampling), "raymarch" (skylut_raymarch_radiance, no tables),
// "error" (false-colour |tables - ray-march| / ray-march), "skyview" (the tables through the
// per-frame sky-view texture, runtime_glsl/skylut_skyview.glsl). Index = the shader's mode value.
const std::vector<std::string>& render_mode_names();
std::optional<int> render_mode_index(std::string_view name);

// SCENE PROFILES: the profile combo's entries. Only "full"
// until scene profiles exist; when they do, fill this from their list and pass the selected
// profile to the bake (viewer_app.cpp, "SCENE PROFILE HOOK").
std::vector<std::string> scene_profile_names();

}  // namespace skylut::viewer
