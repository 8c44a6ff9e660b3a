// Geometry CSV reader for `skylut eval --input`. Strict: a typo in a header or a value is an
// error with its line and column, never a silently skipped row.
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "option_range.hpp"
#include "skylut/cli/cli_commands.hpp"

namespace skylut::cli {
namespace {

constexpr std::array<const char*, 4> kColumns = {"altitude_m", "view_zenith_deg",
                                                 "sun_zenith_deg", "azimuth_deg"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string expected_header() {
  std::string h;
  for (const char* c : kColumns) {  // appended piecewise: GCC 12 warns (-Wrestrict, a false
    if (!h.empty()) h += ',';        // positive) on "" + std::string in this loop
    h += c;
  }
  return h;
}

}  // namespace

std::vector<reference::Geometry> read_geometry_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(path.string() + ": cannot open geometry CSV: " + std::strerror(errno));
  }
  std::vector<reference::Geometry> out;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split(t);
    const std::string where = path.string() + ":" + std::to_string(line_no);
    if (!have_header) {
      bool ok = cells.size() == kColumns.size();
      for (std::size_t i = 0; ok && i < cells.size(); ++i) ok = cells[i] == kColumns[i];
      if (!ok) {
        throw InputError(where + ": header is '" + t + "'; expected exactly '" +
                         expected_header() + "'");
      }
      have_header = true;
      continue;
    }
    if (cells.size() != kColumns.size()) {
      throw InputError(where + ": " + std::to_string(cells.size()) + " values; expected " +
                       std::to_string(kColumns.size()) + " (" + expected_header() + ")");
    }
    std::array<double, 4> v{};
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const char* s = cells[i].c_str();
      char* end = nullptr;
      errno = 0;
      v[i] = std::strtod(s, &end);
      if (cells[i].empty() || *end != '\0' || !std::isfinite(v[i])) {
        throw InputError(where + ": column " + std::to_string(i + 1) + " (" + kColumns[i] +
                         ") = '" + cells[i] + "' is not a finite number");
      }
    }
    reference::Geometry g{v[0], v[1], v[2], v[3]};
    std::string names[4];
    for (std::size_t i = 0; i < kColumns.size(); ++i)
      names[i] = where + ": column " + std::to_string(i + 1) + " (" + kColumns[i] + ")";
    require_geometry(g, names);
    try {
      reference::validate_geometry(g);
    } catch (const std::invalid_argument& e) {
      throw InputError(where + ": " + e.what());
    }
    out.push_back(g);
  }
  if (!have_header) {
    throw InputError(path.string() + ": empty geometry CSV; expected the header '" +
                     expected_header() + "' and one row per geometry");
  }
  return out;
}

}  // namespace skylut::cli
