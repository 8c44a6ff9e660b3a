// Pieces of error messages shared by the parser and validate_atmosphere().
#pragma once

#include <string>

#include "skylut/atmosphere/number_text.hpp"

namespace skylut::atmosphere::detail {

// See skylut/atmosphere/number_text.hpp.
inline std::string format_number(double value) { return number_text(value); }

// "rayleigh.scattering_per_m" + 2 -> "rayleigh.scattering_per_m[2]"
inline std::string index_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

}  // namespace skylut::atmosphere::detail
