// Built with OpenEXR alone (tests/CMakeLists.txt links nothing else): proves that
// skylut/exr_table_reader.hpp is a header-only reader an engine can drop in. Prints what a
// table file holds; exit 1 with the reader's message on a bad file.
#include <cstdio>
#include <exception>

#include "skylut/exr_table_reader.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s TABLE.exr\n", argv[0]);
    return 2;
  }
  try {
    const auto t = skylut::exr_reader::read_table_file(argv[1]);
    std::printf("%s %d x %d, %zu channels, %zu floats\n", t.table.c_str(), t.width, t.height,
                t.channels.size(), t.pixels.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
