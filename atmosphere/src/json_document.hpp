// Strict JSON reading for atmosphere files: positions for syntax errors, no duplicate keys,
// no numbers that overflow a double.
#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

namespace skylut::atmosphere::detail {

// Parses `text` as one JSON document. Throws AtmosphereError naming `source`:
//   "SOURCE:LINE:COLUMN: malformed JSON: ..."  (line and column 1-based, column in characters)
//   "SOURCE:LINE:COLUMN: PATH = 1e999 is out of range; ..."  (number too large for a double)
//   "SOURCE: PATH.key appears twice; ..."  (nlohmann would silently keep the last one)
nlohmann::json parse_json_document(std::string_view text, std::string_view source);

// A JSON path for messages: join_path("mie.phase", "g") == "mie.phase.g", join_path("", "mie")
// == "mie".
std::string join_path(std::string_view parent, std::string_view key);

}  // namespace skylut::atmosphere::detail
