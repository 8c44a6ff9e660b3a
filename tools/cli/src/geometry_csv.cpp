// Geometry CSV reader for `skylut eval --input`. Strict: a typo in a header or a value is an
// error with its line and column, never a silently skipped row.
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "geometry_csv.hpp"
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

// One line without its '\n', refused when longer than kMaxCsvLineBytes or holding a NUL
// byte (strtod would stop at it and read "1\0junk" as 1); false at the end of the file.
bool read_line(std::istream& in, std::string& line, const std::string& where_prefix, int line_no) {
  line.clear();
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (c == '\n') return true;
    if (c == '\0')
      throw InputError(where_prefix + ":" + std::to_string(line_no) + ": a NUL byte at column " +
                       std::to_string(line.size() + 1) + "; a geometry CSV is text");
    if (line.size() == kMaxCsvLineBytes)
      throw InputError(where_prefix + ":" + std::to_string(line_no) + ": line longer than " +
                       std::to_string(kMaxCsvLineBytes) + " bytes; a row is four numbers (" +
                       expected_header() + ")");
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

}  // namespace

GeometryCsvReader::GeometryCsvReader(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(path.string() + ": not a regular file; the geometry CSV is read twice (validated, "
                     "then evaluated), so it must be a file, not a FIFO, a device or a directory");
  in_.open(path, std::ios::binary);
  if (!in_) {
    throw InputError(path.string() + ": cannot open geometry CSV: " + std::strerror(errno));
  }
  std::string line;
  while (read_line(in_, line, path.string(), ++line_no_)) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split(t);
    bool ok = cells.size() == kColumns.size();
    for (std::size_t i = 0; ok && i < cells.size(); ++i) ok = cells[i] == kColumns[i];
    if (!ok) {
      throw InputError(path.string() + ":" + std::to_string(line_no_) + ": header is '" + t +
                       "'; expected exactly '" + expected_header() + "'");
    }
    return;
  }
  throw InputError(path.string() + ": empty geometry CSV; expected the header '" +
                   expected_header() + "' and one row per geometry");
}

bool GeometryCsvReader::next_row(reference::Geometry& g) {
  std::string line;
  while (read_line(in_, line, path_.string(), ++line_no_)) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split(t);
    const std::string where = path_.string() + ":" + std::to_string(line_no_);
    if (cells.size() != kColumns.size()) {
      throw InputError(where + ": " + std::to_string(cells.size()) + " values; expected " +
                       std::to_string(kColumns.size()) + " (" + expected_header() + ")");
    }
    if (++rows_ > kMaxCsvRows)
      throw InputError(where + ": more than " + std::to_string(kMaxCsvRows) +
                       " rows; split the geometries into several files");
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
    g = reference::Geometry{v[0], v[1], v[2], v[3]};
    std::string names[4];
    for (std::size_t i = 0; i < kColumns.size(); ++i)
      names[i] = where + ": column " + std::to_string(i + 1) + " (" + kColumns[i] + ")";
    require_geometry(g, names);
    try {
      reference::validate_geometry(g);
    } catch (const std::invalid_argument& e) {
      throw InputError(where + ": " + e.what());
    }
    return true;
  }
  if (in_.bad()) throw InputError(path_.string() + ": read error: " + std::strerror(errno));
  return false;
}

bool GeometryCsvReader::next(std::vector<reference::Geometry>& out, std::size_t max_rows) {
  out.clear();
  reference::Geometry g;
  while (out.size() < max_rows && next_row(g)) out.push_back(g);
  return !out.empty();
}

std::size_t count_geometry_csv_rows(const std::filesystem::path& path) {
  GeometryCsvReader reader(path);
  std::vector<reference::Geometry> chunk;
  std::size_t rows = 0;
  while (reader.next(chunk, 4096)) rows += chunk.size();
  return rows;
}

std::vector<reference::Geometry> read_geometry_csv(const std::filesystem::path& path) {
  GeometryCsvReader reader(path);
  std::vector<reference::Geometry> out, chunk;
  while (reader.next(chunk, 4096)) out.insert(out.end(), chunk.begin(), chunk.end());
  return out;
}

}  // namespace skylut::cli
