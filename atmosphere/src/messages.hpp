// Pieces of error messages shared by the parser and validate_atmosphere().
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace skylut::detail {

// Shortest text that reads back as the same double ("5.802e-06", "6360000", "nan", "-inf"),
// so a message shows exactly the value that was rejected.
inline std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  // Whole numbers as users write them in JSON ("6000000", not the shorter "6e+06").
  if (value == std::trunc(value) && std::abs(value) < 1e15)
    return std::to_string(static_cast<long long>(value));
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "?";  // cannot happen: 32 chars hold any shortest double
  return std::string(buffer, end);
}

// "rayleigh.scattering_per_m" + 2 -> "rayleigh.scattering_per_m[2]"
inline std::string index_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

}  // namespace skylut::detail
