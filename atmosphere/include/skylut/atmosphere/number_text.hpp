// Numbers in error messages: the shortest text that reads back as the same double, and whole
// numbers as users write them in JSON ("6000000", not "6e+06"), so a message shows exactly the
// value that was rejected. Shared by every library that validates user input.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace skylut::atmosphere {

inline std::string number_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  if (value == std::trunc(value) && std::abs(value) < 1e15)
    return std::to_string(static_cast<long long>(value));
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "?";  // cannot happen: 32 chars hold any shortest double
  return std::string(buffer, end);
}

}  // namespace skylut::atmosphere
