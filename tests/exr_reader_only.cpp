// Built with OpenEXR alone (tests/CMakeLists.txt links nothing else): proves that
// skylut/lut_formats/exr_table_reader.hpp is a header-only reader an engine can drop in. Prints what a
// table file holds; exit 1 with the reader's message on a bad file. With a second argument N,
// also prints the process's peak resident memory and exits 3 if it exceeded N MiB (the fuzz
// regressions: a reader must not allocate what a small file's header claims).
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "skylut/lut_formats/exr_table_reader.hpp"

namespace {
int check_peak_rss(int argc, char** argv, int status) {
  if (argc < 3) return status;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const long peak_mib = u.ru_maxrss / 1024, limit_mib = std::atol(argv[2]);
  std::printf("peak RSS %ld MiB (limit %ld MiB)\n", peak_mib, limit_mib);
  if (peak_mib > limit_mib) {
    std::printf("peak RSS limit exceeded\n");
    return 3;
  }
  return status;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: %s TABLE.exr [MAX_PEAK_RSS_MIB]\n", argv[0]);
    return 2;
  }
  try {
    const auto t = skylut::lut_formats::exr_reader::read_table_file(argv[1]);
    std::printf("%s %d x %d, %zu channels, %zu floats\n", t.table.c_str(), t.width, t.height,
                t.channels.size(), t.pixels.size());
    return check_peak_rss(argc, argv, 0);
  } catch (const std::exception& e) {
    std::printf("%s\n", e.what());
    return check_peak_rss(argc, argv, 1);
  }
}
