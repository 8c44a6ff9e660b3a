// Option values written as text: table sizes ("40x112x40x10") and ranges ("0,2000"), parsed
// one way for every program that takes them (`skylut bake`, `skylut view`): the text forms of a
// scene profile's sizes and ranges. Header-only.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace skylut::scene_profiles {

// "256x64" -> {256, 64}: exactly `count` integers joined by 'x'. Anything else is rejected by a
// std::invalid_argument "OPTION = 'TEXT' is not SHAPE[: 'PART' is not an integer]"; `shape`
// names the form, e.g. "MUxR (integers joined by 'x', e.g. 256x64)".
inline std::vector<int> parse_size(const std::string& option, const std::string& text, std::size_t count,
                                   const std::string& shape) {
  const std::string rejected = option + " = '" + text + "' is not " + shape;
  std::vector<int> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find('x', begin);
    const std::string part = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    try {
      std::size_t used = 0;
      const int v = std::stoi(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
      out.push_back(v);
    } catch (const std::logic_error&) {  // invalid_argument or out_of_range
      throw std::invalid_argument(rejected + ": '" + part + "' is not an integer");
    }
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  if (out.size() != count) throw std::invalid_argument(rejected);
  return out;
}

// "MIN,MAX" -> {MIN, MAX}: two numbers joined by a comma, MIN <= MAX. `example` (e.g. "0,2000")
// goes into the std::invalid_argument that rejects anything else.
inline std::pair<double, double> parse_range(const std::string& option, const std::string& text,
                                             const std::string& example) {
  const std::string expected = "; expected MIN,MAX, e.g. " + example;
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw std::invalid_argument(option + " = '" + text + "'" + expected);
  double v[2];
  const std::string parts[2] = {text.substr(0, comma), text.substr(comma + 1)};
  for (int k = 0; k < 2; ++k) {
    try {
      std::size_t used = 0;
      v[k] = std::stod(parts[k], &used);
      if (used != parts[k].size()) throw std::invalid_argument(parts[k]);
    } catch (const std::logic_error&) {
      throw std::invalid_argument(option + " = '" + text + "': '" + parts[k] + "' is not a number" + expected);
    }
  }
  if (!(v[0] <= v[1])) throw std::invalid_argument(option + " = '" + text + "': MIN > MAX" + expected);
  return {v[0], v[1]};
}

}  // namespace skylut::scene_profiles
