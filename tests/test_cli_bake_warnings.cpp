// A bake's warnings recorded in the manifest (docs/lut_format.md "warnings") and shown by
// `skylut info`, through the executable; float32 precision of radii warned about by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {

using nlohmann::json;
using skylut::test::CmdResult;
using skylut::test::contains;
using skylut::test::slurp;
namespace fs = std::filesystem;

// The small sizes of test_cli_bake.cpp: a bake takes well under a second.
const std::string kSmall = " --size-transmittance 64x16 --size-scattering 8x16x8x4";

class CliBakeWarnings : public skylut::test::CliTest {
 protected:
  // Bakes the earth preset changed by `edit` into dir_/lut; skips without OpenCL.
  template <class Edit>
  CmdResult bake(Edit edit) {
    json doc = json::parse(run("preset earth").out);
    edit(doc);
    const fs::path atm = write("atm.json", doc.dump());
    return run("bake -q --atmosphere '" + atm.string() + "' --out '" + lut().string() + "'" + kSmall);
  }
  fs::path lut() const { return dir_ / "lut"; }
  json manifest() const { return json::parse(slurp(lut() / "skylut.json")); }
};

#define BAKED(result)                                                                    \
  do {                                                                                   \
    if ((result).exit_code == 1 && contains((result).err, "OpenCL"))                     \
      GTEST_SKIP() << "no OpenCL device: " << (result).err;                              \
    ASSERT_EQ((result).exit_code, 0) << (result).err;                                    \
  } while (0)

TEST_F(CliBakeWarnings, CleanBakeRecordsNone) {
  const CmdResult r = bake([](json&) {});
  BAKED(r);
  EXPECT_FALSE(manifest().contains("warnings"));  // absent when the bake did not warn
  EXPECT_FALSE(contains(run("info '" + lut().string() + "'").out, "warning"));
}

TEST_F(CliBakeWarnings, PlanetBeyondFloat32ResolutionWarnsAndTheManifestKeepsIt) {
  // Before: a 1e12 m planet with a 100 km atmosphere baked with no warning at transmittance
  // p99 100 %. Float32 rounds radii there by 32768 m, 27 times the Mie scale height.
  const CmdResult r = bake([](json& d) {
    d["bottom_radius_m"] = 1e12;
    d["top_radius_m"] = 1e12 + 1e5;
  });
  BAKED(r);
  EXPECT_TRUE(contains(r.err, "skylut: warning: float32 precision")) << r.err;
  EXPECT_TRUE(contains(r.err, "32768 m")) << r.err;
  const json m = manifest();
  ASSERT_EQ(m["warnings"].size(), 1u) << m["warnings"].dump();
  const std::string w = m["warnings"][0].get<std::string>();
  EXPECT_TRUE(contains(w, "float32 precision")) << w;
  EXPECT_TRUE(contains(r.err, w)) << "the manifest holds the printed warning word for word";
  const CmdResult info = run("info '" + lut().string() + "'");
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(contains(info.out, "warnings           1")) << info.out;
  EXPECT_TRUE(contains(info.out, "warning: " + w)) << info.out;
  const CmdResult info_json = run("info --json '" + lut().string() + "'");
  EXPECT_EQ(json::parse(info_json.out)["manifest"]["warnings"][0], w);
  const CmdResult check = run("check '" + lut().string() + "'");
  EXPECT_EQ(check.exit_code, 0) << check.err;  // valid tables: a warning is no failure
  EXPECT_TRUE(contains(check.out, "warning: bake: " + w)) << check.out;
}

TEST_F(CliBakeWarnings, DenseAtmosphereWarningIsRecorded) {
  // Before: coefficients x1000 warned on stderr only.
  const CmdResult r = bake([](json& d) {
    for (const char* c : {"rayleigh", "mie"})
      for (const char* f : {"scattering_per_m", "extinction_per_m"})
        if (d[c].contains(f))
          for (auto& v : d[c][f]) v = v.get<double>() * 1000;
  });
  BAKED(r);
  const json m = manifest();
  ASSERT_FALSE(m["warnings"].empty());
  EXPECT_TRUE(contains(m["warnings"][0].get<std::string>(), "optically thick")) << m["warnings"].dump();
  EXPECT_TRUE(contains(run("info '" + lut().string() + "'").out, "warning: optically thick"));
}

TEST_F(CliBakeWarnings, ShapesTheTablesResolvePoorlyWarn) {
  // Before: a 1 m planet with 100 km of air (radiance p99 144 %) and a constant-density
  // atmosphere (p99 12.6 %) baked without any warning.
  CmdResult r = bake([](json& d) {
    d["bottom_radius_m"] = 1;
    d["top_radius_m"] = 100001;
  });
  BAKED(r);
  EXPECT_TRUE(contains(manifest()["warnings"].dump(), "atmosphere thicker than 3 planet radii")) << r.err;
  r = bake([](json& d) {
    d["rayleigh"]["density"] = {{"type", "constant"}};
    d["mie"]["density"] = {{"type", "constant"}};
  });
  BAKED(r);
  const std::string w = manifest()["warnings"].dump();
  EXPECT_TRUE(contains(w, "rayleigh density at the top of the atmosphere is 1 of the ground's")) << w;
  EXPECT_TRUE(contains(w, "mie density at the top")) << w;
}

TEST_F(CliBakeWarnings, AccuracyFailsWhenTheReferenceDidNotConverge) {
  // Before: the Earth's coefficients x1000 gave converged: false at tolerance 1e-8 and
  // accuracy still exited 0. Measured: 2 of the 800 evaluations of --count 400 miss it.
  const CmdResult r = bake([](json& d) {
    for (const char* c : {"rayleigh", "mie"})
      for (const char* f : {"scattering_per_m", "extinction_per_m"})
        if (d[c].contains(f))
          for (auto& v : d[c][f]) v = v.get<double>() * 1000;
  });
  BAKED(r);
  const CmdResult acc = run("accuracy -q --count 400 --lut '" + lut().string() + "'");
  EXPECT_EQ(acc.exit_code, 1) << acc.err;
  EXPECT_TRUE(contains(acc.err, "the reference did not converge to --tolerance 1e-08 for ")) << acc.err;
  EXPECT_TRUE(contains(acc.out, "reference not converged: ")) << acc.out;  // the report is complete
  const CmdResult acc_json = run("accuracy -q --json --count 400 --lut '" + lut().string() + "'");
  EXPECT_EQ(acc_json.exit_code, 1);
  EXPECT_GT(json::parse(acc_json.out)["reference_not_converged"].get<int>(), 0);
}

TEST_F(CliBakeWarnings, MalformedWarningsAreRejectedNamingTheField) {
  const CmdResult r = bake([](json&) {});
  BAKED(r);
  json m = manifest();
  m["warnings"] = {"fine", 7};
  std::ofstream(lut() / "skylut.json", std::ios::binary) << m.dump(2);
  const CmdResult info = run("info '" + lut().string() + "'");
  EXPECT_EQ(info.exit_code, 2) << info.err;
  EXPECT_TRUE(contains(info.err, "skylut.json")) << info.err;
  EXPECT_TRUE(contains(info.err, "warnings[1]: 7; expected a string")) << info.err;
  m["warnings"] = "none";
  std::ofstream(lut() / "skylut.json", std::ios::binary) << m.dump(2);
  EXPECT_EQ(run("info '" + lut().string() + "'").exit_code, 2);
  m.erase("warnings");  // a manifest from before the field: no warnings, still valid
  std::ofstream(lut() / "skylut.json", std::ios::binary) << m.dump(2);
  EXPECT_EQ(run("info '" + lut().string() + "'").exit_code, 0);
}

}  // namespace
