// The geometry CSV of `skylut eval --input`, read row by row so that a million rows need no
// more memory than one chunk. The format and its messages: read_geometry_csv (cli_commands.hpp).
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "skylut/reference/reference.hpp"

namespace skylut::cli {

// Longest line read: four numbers in %.17g (what `geometry-set` writes) are under 100 bytes;
// a longer line is not a geometry row (a binary file, a file without newlines) and is refused
// before it is held in memory.
inline constexpr std::size_t kMaxCsvLineBytes = 1024;

// Most rows of one CSV: geometry-set's largest --count (10^7), so every set it writes reads back.
inline constexpr std::size_t kMaxCsvRows = 10'000'000;

class GeometryCsvReader {
 public:
  // Opens `path`, which must be a regular file (a FIFO or a device such as /dev/zero is
  // refused: the file is read twice, once to validate, once to evaluate), and reads the header.
  explicit GeometryCsvReader(const std::filesystem::path& path);
  // Appends up to `max_rows` validated rows to `out` (cleared first); false at the end.
  bool next(std::vector<reference::Geometry>& out, std::size_t max_rows);

 private:
  bool next_row(reference::Geometry& g);  // false at the end of the file

  std::filesystem::path path_;
  std::ifstream in_;
  int line_no_ = 0;
  std::size_t rows_ = 0;
};

// Reads every row of `path` to validate it and returns their count, holding none of them.
std::size_t count_geometry_csv_rows(const std::filesystem::path& path);

}  // namespace skylut::cli
