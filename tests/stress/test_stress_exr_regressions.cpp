// Regressions of what fuzz/fuzz_exr_table.cpp found (docs/testing.md "Fuzzing"), written out as
// tests of the reader's contract: a header that claims more than the file holds is rejected
// with a LutError before OpenEXR sizes a buffer from it. The fuzzer's own input is replayed by
// ctest `fuzz.replay_exr_table` (fuzz/regressions/exr_table/oom_attribute_claims_2gb.exr);
// these variants are built from a valid table so that each names one header field. Labels
// `unit;fuzz`.
#include <sys/resource.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace {
using namespace skylut;
using namespace skylut::lut_formats;
namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("skylut_exr_regressions_" + std::to_string(::getpid()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

// A small valid transmittance table file (ZIP or uncompressed), as bytes.
std::vector<char> valid_table(const fs::path& dir, Compression compression) {
  const atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
  Table t;
  t.meta.kind = TableKind::transmittance;
  t.meta.size_r = 4;
  t.meta.size_mu = 8;
  t.meta.bottom_radius_m = a.bottom_radius_m;
  t.meta.top_radius_m = a.top_radius_m;
  t.meta.atmosphere_json = atmosphere::atmosphere_to_json(a);
  t.meta.generator_version = "0.1.0";
  t.meta.quadrature = "gauss-legendre-8-geometric";
  t.meta.samples = 8;
  t.pixels.assign(std::size_t(8) * 4 * 3, 0.5f);
  const fs::path p = dir / "valid.exr";
  write_table(p, t, {compression});
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Offset of the value of header attribute `name` (after its name, type and size fields).
std::size_t value_offset(const std::vector<char>& bytes, const std::string& name, const std::string& type) {
  const std::string key = name + '\0' + type + '\0';
  const auto it = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  EXPECT_NE(it, bytes.end()) << name;
  return std::size_t(it - bytes.begin()) + key.size() + 4;
}

void put_i32(std::vector<char>& bytes, std::size_t at, std::int32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = char((std::uint32_t(v) >> (8 * i)) & 0xff);
}

long peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

// Reads `bytes` as a table file: must throw LutError whose message contains `what`, and the
// process must not have needed 256 MiB (a valid 8 x 4 table needs ~1 MiB; OpenEXR 3.1 without
// the check allocated 2 GiB for the string case and 8 GiB of offsets for the tall window).
void expect_rejected(const fs::path& dir, const std::vector<char>& bytes, const std::string& what) {
  const fs::path p = dir / "damaged.exr";
  std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  for (int header_only = 0; header_only < 2; ++header_only) {
    try {
      if (header_only) (void)read_table_metadata(p);
      else (void)read_table(p);
      ADD_FAILURE() << "accepted; expected a LutError about " << what;
    } catch (const LutError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  EXPECT_LT(peak_rss_mib(), 256) << what;
}

TEST(FuzzRegressions, StringAttributeClaimingMoreThanTheFileIsRejected) {
  const fs::path dir = temp_dir();
  std::vector<char> bytes = valid_table(dir, Compression::zip);
  put_i32(bytes, value_offset(bytes, "skylut:atmosphere", "string") - 4, 1868759040);  // the fuzzer's 1.87 GB
  expect_rejected(dir, bytes, "attribute \"skylut:atmosphere\" claims 1868759040 bytes");
  fs::remove_all(dir);
}

TEST(FuzzRegressions, DataWindowTallerThanTheFileIsRejected) {
  const fs::path dir = temp_dir();
  for (Compression c : {Compression::zip, Compression::none}) {
    std::vector<char> bytes = valid_table(dir, c);
    put_i32(bytes, value_offset(bytes, "dataWindow", "box2i") + 12, 1 << 30);  // max.y
    expect_rejected(dir, bytes, "image needs at least");
  }
  fs::remove_all(dir);
}

TEST(FuzzRegressions, DataWindowWiderThanTheFileIsRejected) {
  const fs::path dir = temp_dir();
  for (Compression c : {Compression::zip, Compression::none}) {
    std::vector<char> bytes = valid_table(dir, c);
    put_i32(bytes, value_offset(bytes, "dataWindow", "box2i") + 8, 1 << 28);  // max.x
    expect_rejected(dir, bytes, "image needs at least");
  }
  fs::remove_all(dir);
}

TEST(FuzzRegressions, DeclaredSizeThatDisagreesWithTheTypeIsRejected) {
  // OpenEXR reads a known type by its own length and goes on from there, so a declared size
  // that disagrees shifts every following attribute (the fuzzer's second input,
  // fuzz/regressions/exr_table/oom_chlist_size_disagrees.exr, turned the rest of the header into
  // an attribute of unknown type claiming 1.95 GB).
  const fs::path dir = temp_dir();
  std::vector<char> bytes = valid_table(dir, Compression::zip);
  put_i32(bytes, value_offset(bytes, "compression", "compression") - 4, 2);
  expect_rejected(dir, bytes, "attribute \"compression\" of type \"compression\" has size 2; expected 1");
  bytes = valid_table(dir, Compression::zip);
  const std::size_t at = value_offset(bytes, "channels", "chlist") - 4;
  const std::int32_t size = std::int32_t(std::uint8_t(bytes[at])) | std::int32_t(std::uint8_t(bytes[at + 1])) << 8;
  put_i32(bytes, at, size - 18);  // the list (3 channels and its terminator) overruns the declared size
  expect_rejected(dir, bytes, "attribute \"channels\" of type \"chlist\" has size");
  fs::remove_all(dir);
}

TEST(FuzzRegressions, CompressionOtherThanZipOrNoneIsRejected) {
  // docs/lut_format.md allows ZIP or no compression; for the others no bound on the
  // compression ratio would keep a small file from claiming a huge image.
  const fs::path dir = temp_dir();
  std::vector<char> bytes = valid_table(dir, Compression::zip);
  bytes[value_offset(bytes, "compression", "compression")] = 4;  // PIZ
  expect_rejected(dir, bytes, "compression 4; expected ZIP or none");
  fs::remove_all(dir);
}

TEST(FuzzRegressions, ValidTablesStillRead) {
  const fs::path dir = temp_dir();
  for (Compression c : {Compression::zip, Compression::none}) {
    const std::vector<char> bytes = valid_table(dir, c);
    const fs::path p = dir / "again.exr";
    std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    EXPECT_EQ(read_table(p).pixels.size(), std::size_t(8 * 4 * 3));
  }
  fs::remove_all(dir);
}

}  // namespace
