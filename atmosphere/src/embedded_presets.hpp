// The preset files, embedded at build time by cmake/embed_files.cmake (generated
// embedded_presets.cpp in the build tree).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace skylut::atmosphere::detail {

// (name, JSON text) per atmosphere/presets/NAME.json, text byte for byte, sorted by name.
const std::vector<std::pair<std::string, std::string>>& embedded_presets();

}  // namespace skylut::atmosphere::detail
