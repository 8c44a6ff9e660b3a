// `skylut export DIR --format raw|exr-rgb --out OUT [--half]` through the executable: the raw
// textures are the engine-table loader's bytes exactly (float32) or each value rounded once to
// float16; exr-rgb is a valid baked directory of the same tables; bad input leaves OUT as it was.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <Imath/half.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/runtime_cpp/params_export.hpp"

namespace skylut::test {
namespace {

class CliExport : public CliTest {
 protected:
  fs::path bake(const std::string& name, const std::string& extra = "") {
    const fs::path out = dir_ / name;
    const CmdResult r = run("bake -q --preset earth --out '" + out.string() + "'" + kSmallBake + extra);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }
  nlohmann::json manifest(const fs::path& dir) { return nlohmann::json::parse(slurp(dir / "skylut.json")); }
};

TEST_F(CliExport, RawTexturesAreTheLoadersBytes) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut"), out = dir_ / "raw";
  const CmdResult r = run("export '" + lut.string() + "' --format raw --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "writing transmittance.bin")) << r.err;  // progress on stderr
  EXPECT_EQ(entries(out), (std::set<std::string>{"scattering_mie.bin", "scattering_rayleigh.bin", "skylut.json",
                                                 "transmittance.bin"}));
  const auto j = manifest(out);
  EXPECT_EQ(j["skylut_export_version"], 1);
  EXPECT_EQ(j["format"], "raw");
  EXPECT_EQ(j["byte_order"], "little-endian");
  EXPECT_EQ(j["params_std140_base64"], manifest(lut)["params_std140_base64"]);
  EXPECT_EQ(j["params"], manifest(lut)["params"]);
  const runtime_cpp::EngineTables tables = runtime_cpp::load_engine_tables(lut);
  for (const auto* t : {&tables.transmittance, &tables.scattering_rayleigh, &tables.scattering_mie}) {
    ASSERT_TRUE(t->has_value());
    const auto& tex = **t;
    const auto& e = j["textures"][tex.name];
    EXPECT_EQ(e["file"], tex.name + ".bin");
    EXPECT_EQ(e["width"], tex.width);
    EXPECT_EQ(e["height"], tex.height);
    EXPECT_EQ(e["depth"], tex.depth);
    EXPECT_EQ(e["dimensions"], tex.dimensions);
    EXPECT_EQ(e["channels"], 4);
    EXPECT_EQ(e["type"], "float32");
    EXPECT_EQ(e["gl_internal_format"], "RGBA32F");
    const std::string bytes = slurp(out / (tex.name + ".bin"));
    ASSERT_EQ(bytes.size(), tex.bytes()) << tex.name;
    EXPECT_EQ(e["bytes"], bytes.size());
    EXPECT_EQ(std::memcmp(bytes.data(), tex.rgba.data(), bytes.size()), 0) << tex.name;  // host is little-endian
    EXPECT_EQ(e["sha256"], lut_formats::file_sha256(out / (tex.name + ".bin")));
  }
  EXPECT_EQ(j["textures"]["transmittance"]["dimensions"], 2);
  EXPECT_EQ(j["textures"]["scattering_mie"]["width"], 4 * 8);  // size_nu * size_mu_s
  EXPECT_EQ(j["textures"]["scattering_mie"]["depth"], 8);      // size_r
}

// Each value rounded once to float16: decoding gives Imath's rounding of the float exactly, and
// the relative error is at most 2^-11 (binary16 keeps 10 fraction bits: half an ulp is 2^-11 of
// the value) for normal values, at most 2^-25 absolute below 2^-14 (subnormal spacing 2^-24).
TEST_F(CliExport, HalfRoundsEachValueOnceToFloat16) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut"), out = dir_ / "half";
  const CmdResult r = run("export -q '" + lut.string() + "' --format raw --half --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // -q
  const auto j = manifest(out);
  const runtime_cpp::EngineTables tables = runtime_cpp::load_engine_tables(lut);
  double worst_relative = 0.0;
  for (const auto* t : {&tables.transmittance, &tables.scattering_rayleigh, &tables.scattering_mie}) {
    const auto& tex = **t;
    EXPECT_EQ(j["textures"][tex.name]["type"], "float16");
    EXPECT_EQ(j["textures"][tex.name]["gl_internal_format"], "RGBA16F");
    const std::string bytes = slurp(out / (tex.name + ".bin"));
    ASSERT_EQ(bytes.size(), tex.rgba.size() * 2) << tex.name;
    for (std::size_t i = 0; i < tex.rgba.size(); ++i) {
      std::uint16_t bits = 0;
      std::memcpy(&bits, bytes.data() + 2 * i, 2);
      Imath::half h;
      h.setBits(bits);
      const float v = tex.rgba[i], back = h;
      ASSERT_EQ(bits, Imath::half(v).bits()) << tex.name << " value " << i;
      if (std::fabs(v) >= 6.103515625e-05f) worst_relative = std::max(worst_relative, std::fabs(double(back) - v) / std::fabs(v));
      else ASSERT_LE(std::fabs(back - v), std::ldexp(1.0, -25)) << tex.name << " value " << i;
    }
  }
  EXPECT_LE(worst_relative, std::ldexp(1.0, -11));
  EXPECT_GT(worst_relative, 0.0);  // the values really were rounded
}

TEST_F(CliExport, ExrRgbIsABakedDirectoryOfTheSameTables) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut"), out = dir_ / "exr";
  ASSERT_EQ(run("export -q '" + lut.string() + "' --format exr-rgb --out '" + out.string() + "'").exit_code, 0);
  EXPECT_EQ(entries(out), (std::set<std::string>{"scattering_mie.exr", "scattering_rayleigh.exr", "skylut.json",
                                                 "transmittance.exr"}));
  const CmdResult c = run("check '" + out.string() + "'");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  const auto a = manifest(lut), b = manifest(out);
  for (const char* key : {"transmittance", "scattering_rayleigh", "scattering_mie"})
    EXPECT_EQ(b["tables"][key]["content_hash"], a["tables"][key]["content_hash"]) << key;
  EXPECT_EQ(b["params_std140_base64"], a["params_std140_base64"]);
  // --half: HALF scattering files, the transmittance stays FLOAT (the format requires it).
  const fs::path half = dir_ / "exr_half";
  ASSERT_EQ(run("export -q '" + lut.string() + "' --format exr-rgb --half --out '" + half.string() + "'").exit_code, 0);
  EXPECT_EQ(run("check '" + half.string() + "'").exit_code, 0);
  const auto h = manifest(half);
  EXPECT_EQ(h["tables"]["scattering_mie"]["precision"], "half");
  EXPECT_EQ(h["tables"]["transmittance"]["precision"], "float");
  EXPECT_EQ(h["tables"]["transmittance"]["content_hash"], a["tables"]["transmittance"]["content_hash"]);
}

TEST_F(CliExport, BadInputLeavesTheOutputAsItWas) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut"), out = dir_ / "raw";
  ASSERT_EQ(run("export -q '" + lut.string() + "' --format raw --out '" + out.string() + "'").exit_code, 0);
  const auto before = snapshot(out);
  const fs::path broken = dir_ / "broken";
  fs::copy(lut, broken);
  std::ofstream(broken / "scattering_mie.exr", std::ios::binary | std::ios::app) << "junk";
  struct Case {
    std::string args;
    std::vector<std::string> needles;
  };
  for (const Case& c : {Case{"'" + lut.string() + "' --format png", {"--format", "png", "raw, exr-rgb"}},
                        Case{"'" + (dir_ / "nothing").string() + "' --format raw", {"nothing"}},
                        Case{"'" + broken.string() + "' --format raw", {"scattering_mie.exr", "bytes"}},
                        Case{"'" + broken.string() + "' --format exr-rgb", {"scattering_mie.exr"}}}) {
    const CmdResult r = run("export -q " + c.args + " --out '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    for (const auto& n : c.needles) EXPECT_TRUE(contains(r.err, n)) << c.args << ": " << n << " in " << r.err;
    EXPECT_TRUE(snapshot(out) == before) << c.args;
  }
  // No temporaries left next to OUT (the lock file stays, as a bake's does).
  EXPECT_EQ(entries(dir_), (std::set<std::string>{".lut.lock", ".raw.lock", "broken", "lut", "raw", "stderr", "stdout"}));
  const CmdResult help = run("export --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(contains(help.out, "--format")) << help.out;
}

}  // namespace
}  // namespace skylut::test
