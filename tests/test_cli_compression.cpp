// `skylut bake --compression`: each allowed compression reaches the files (and `check` accepts
// them), the default is none (docs/benchmarks.md "Writing the tables"), --no-compression still
// means none, and another name is a usage error naming the allowed ones.
#include <filesystem>
#include <string>

#include <sys/wait.h>

#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <gtest/gtest.h>

#include "cli_harness.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::opencl_available;
using skylut::test::contains;

const std::string& kSmall = skylut::test::kSmallBake;

Imf::Compression compression_of(const fs::path& file) {
  Imf::InputFile in(file.c_str());
  return in.header().compression();
}

class CliCompression : public skylut::test::CliTest {};

TEST_F(CliCompression, EachCompressionReachesBothFiles) {
  if (!opencl_available()) GTEST_SKIP() << "no OpenCL device: `skylut devices` exits non-zero";
  struct Case {
    std::string args;
    Imf::Compression want;
  };
  for (const Case& c : {Case{"", Imf::NO_COMPRESSION}, Case{" --compression none", Imf::NO_COMPRESSION},
                        Case{" --compression zip", Imf::ZIP_COMPRESSION},
                        Case{" --compression zips", Imf::ZIPS_COMPRESSION},
                        Case{" --compression zip --no-compression", Imf::NO_COMPRESSION}}) {
    const fs::path out = dir_ / "out";
    fs::remove_all(out);
    const auto r = run("bake -q --preset earth --out '" + out.string() + "'" + kSmall + c.args);
    ASSERT_EQ(r.exit_code, 0) << c.args << "\n" << r.err;
    for (const char* file : {skylut::lut_formats::kTransmittanceFile, skylut::lut_formats::kScatteringRayleighFile,
                              skylut::lut_formats::kScatteringMieFile})
      EXPECT_EQ(compression_of(out / file), c.want) << c.args << " " << file;
    const auto check = run("check '" + out.string() + "'");
    EXPECT_EQ(check.exit_code, 0) << c.args << "\n" << check.err;
  }
}

TEST_F(CliCompression, OtherNamesAreAUsageError) {
  for (const std::string bad : {"piz", "ZIP", "\"\""}) {
    const auto r = run("bake -q --preset earth --out '" + (dir_ / "x").string() + "' --compression " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_TRUE(contains(r.err, "--compression")) << r.err;
    EXPECT_TRUE(contains(r.err, "none,zip,zips")) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x")) << bad;
  }
}

}  // namespace
