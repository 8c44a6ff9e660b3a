// The embedded presets (atmosphere/presets/*.json): lookup by name.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "embedded_presets.hpp"
#include "skylut/atmosphere/atmosphere.hpp"

namespace skylut::atmosphere {
namespace {

const std::string* find_preset(std::string_view name) {
  for (const auto& [preset_name, text] : detail::embedded_presets()) {
    if (preset_name == name) return &text;
  }
  return nullptr;
}

[[noreturn]] void throw_unknown(std::string_view name) {
  std::string known;
  for (const std::string& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw AtmosphereError("unknown preset '" + std::string(name) + "'; known presets: " + known);
}

}  // namespace

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& entry : detail::embedded_presets()) names.push_back(entry.first);
  std::sort(names.begin(), names.end());  // the generator sorts too; this keeps the promise
  return names;
}

const std::string& preset_json(std::string_view name) {
  if (const std::string* text = find_preset(name)) return *text;
  throw_unknown(name);
}

Atmosphere preset_atmosphere(std::string_view name) {
  return parse_atmosphere_json(preset_json(name), "preset '" + std::string(name) + "'");
}

}  // namespace skylut::atmosphere
