// Built by run_consumer_test.sh with nothing but `pkg-config --cflags --libs skylut`: the
// table-reader path of an engine that does not use CMake (no OpenCL, Vulkan or OIIO). Loads a
// baked directory as an engine would and prints what it would upload, one line:
//   transmittance WxH scattering WxHxD params 208 schema N
#include <cstdio>
#include <exception>

#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/lut_formats/lut_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pkgconfig_reader BAKED_DIR\n");
    return 2;
  }
  try {
    const skylut::runtime_cpp::EngineTables t = skylut::runtime_cpp::load_engine_tables(argv[1]);
    if (!t.transmittance || !t.scattering_rayleigh) throw std::runtime_error("tables missing");
    std::printf("transmittance %dx%d scattering %dx%dx%d params %zu schema %d\n", t.transmittance->width,
                t.transmittance->height, t.scattering_rayleigh->width, t.scattering_rayleigh->height,
                t.scattering_rayleigh->depth, sizeof t.params, skylut::lut_formats::kSchemaVersion);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pkgconfig_reader: %s\n", e.what());
    return 1;
  }
  return 0;
}
