// libFuzzer target: the EXR table reader (docs/lut_format.md, lut_formats/src/exr_table_io.cpp)
// and what an engine does next with an accepted table. Any input must either be rejected with
// skylut::lut_formats::LutError (anything else escaping is a crash: the reader promises only that), or
// be accepted, and then the reader's promises must hold: sizes and channels agree with the
// metadata, every texel is finite, the content hash is the pixels', the header-only reader
// agrees, the embedded atmosphere parses with the table's radii; and the CPU sampler must
// sample the table without a sanitizer report (values are not checked: a valid file may hold
// absurd but finite texels). The bytes go through a memfd (read_table takes a path).
// Built with -fsanitize=fuzzer,address,undefined by fuzz/CMakeLists.txt; the same function runs
// the committed corpus in every build (fuzz/replay_main.cpp, ctest `fuzz.replay_*`).
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace {
[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz_exr_table: %s\n%s\n", what, detail.c_str());
  std::abort();
}

// One memfd per process, rewritten for every input.
struct MemFile {
  int fd = -1;
  std::string path;
  MemFile() {
    fd = memfd_create("skylut-fuzz.exr", 0);
    if (fd < 0) fail("memfd_create failed");
    path = "/proc/self/fd/" + std::to_string(fd);
  }
  void write(const std::uint8_t* data, std::size_t size) const {
    if (ftruncate(fd, 0) != 0) fail("ftruncate failed");
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = pwrite(fd, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) fail("pwrite failed");
      done += static_cast<std::size_t>(n);
    }
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skylut;
  static const MemFile file;
  file.write(data, size);

  std::optional<lut_formats::TableMetadata> header;
  try {
    header = lut_formats::read_table_metadata(file.path);
  } catch (const lut_formats::LutError&) {
  }
  lut_formats::Table table;
  try {
    table = lut_formats::read_table(file.path);
  } catch (const lut_formats::LutError&) {
    return 0;
  }
  // Accepted: the reader's promises.
  const lut_formats::TableMetadata& m = table.meta;
  if (!header) fail("read_table accepts what read_table_metadata rejects");
  if (header->content_hash != m.content_hash || header->size_r != m.size_r || header->size_mu != m.size_mu)
    fail("read_table and read_table_metadata disagree");
  const std::size_t expected = static_cast<std::size_t>(m.width()) * static_cast<std::size_t>(m.height()) *
                               m.channel_names().size();
  if (table.pixels.size() != expected) fail("pixel count does not match the metadata");
  for (const float v : table.pixels)
    if (!std::isfinite(v)) fail("a non-finite texel was accepted");
  if (lut_formats::content_hash(table) != m.content_hash) fail("content hash does not match the pixels");
  atmosphere::Atmosphere atmosphere;
  try {
    atmosphere = atmosphere::parse_atmosphere_json(m.atmosphere_json, "skylut:atmosphere");
  } catch (const atmosphere::AtmosphereError& e) {
    fail("accepted table whose atmosphere does not parse", e.what());
  }
  if (atmosphere.bottom_radius_m != m.bottom_radius_m || atmosphere.top_radius_m != m.top_radius_m)
    fail("accepted table whose radii disagree with its atmosphere");

  // What an engine does next: sample it (no value checks; sanitizers watch the indexing).
  const bool transmittance = m.kind == lut_formats::TableKind::transmittance;
  const runtime_cpp::CpuSampler cpu(atmosphere, transmittance ? std::optional<lut_formats::Table>(table) : std::nullopt,
                            transmittance ? std::nullopt : std::optional<lut_formats::Table>(table));
  const double H = atmosphere.thickness_m();
  for (const double h : {-1.0, 0.0, 0.5 * H, H, 2.0 * H})
    for (const double vz : {0.0, 89.0, 90.0, 91.0, 180.0})
      for (const double sz : {0.0, 90.0, 120.0}) (void)cpu.sample(h, vz, sz, 45.0);
  return 0;
}
