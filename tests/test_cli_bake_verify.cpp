// `skylut bake` measures its own tables (docs/lut_format.md "verification"): the manifest, the
// --json output and `skylut info` carry what it measured; --verify 0 skips it; --max-error
// refuses a bake above its limit with exit 4 and leaves an existing table untouched.
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::CmdResult;
using skylut::test::contains;
using skylut::test::entries;
using skylut::test::slurp;
using skylut::test::snapshot;

const std::string& kSmall = skylut::test::kSmallBake;

class CliBakeVerify : public skylut::test::CliTest {
 protected:
  CmdResult bake(const fs::path& out, const std::string& args) {
    return run("bake -q --preset earth --out '" + out.string() + "'" + kSmall + " " + args);
  }
  static nlohmann::json manifest(const fs::path& dir) {
    return nlohmann::json::parse(slurp(dir / "skylut.json"));
  }
};

TEST_F(CliBakeVerify, TheManifestJsonAndInfoCarryTheVerification) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  const CmdResult r = bake(out, "--verify 300 --verify-seed 7 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = manifest(out).at("verification");
  EXPECT_EQ(v.at("samples").get<int>(), 300);
  EXPECT_EQ(v.at("twilight_samples").get<int>(), 150);  // half from the twilight focus
  EXPECT_EQ(v.at("seed").get<int>(), 7);
  for (const char* q : {"transmittance", "radiance", "radiance_sun_up"}) {
    const auto& e = v.at(q);
    SCOPED_TRACE(q);
    // Statistics of relative errors: ordered, finite, non-negative.
    EXPECT_GE(e.at("median").get<double>(), 0.0);
    EXPECT_LE(e.at("median").get<double>(), e.at("p99").get<double>());
    EXPECT_LE(e.at("p99").get<double>(), e.at("max").get<double>());
    EXPECT_GT(e.at("count").get<int>(), 0);
  }
  // Every geometry has a transmittance; the all-suns radiance counts each one too.
  EXPECT_EQ(v.at("transmittance").at("count").get<int>(), 300);
  EXPECT_EQ(v.at("radiance").at("count").get<int>(), 300);
  const auto& worst = v.at("worst");
  EXPECT_EQ(worst.at("quantity"), "radiance");
  EXPECT_DOUBLE_EQ(worst.at("error").get<double>(), v.at("radiance").at("max").get<double>());
  // Inside the table's domain (earth: 0-100 km, suns 0-120 deg; azimuths 0-360 deg in the
  // uniform half, 0-180 deg in the twilight half).
  EXPECT_GE(worst.at("altitude_m").get<double>(), 0.0);
  EXPECT_LE(worst.at("altitude_m").get<double>(), 100000.0);
  EXPECT_LE(worst.at("sun_zenith_deg").get<double>(), 120.0);
  EXPECT_GE(worst.at("azimuth_deg").get<double>(), 0.0);
  EXPECT_LE(worst.at("azimuth_deg").get<double>(), 360.0);

  // --json prints the manifest's own record.
  const auto printed = nlohmann::json::parse(r.out);
  EXPECT_EQ(printed.at("verification"), v);
  EXPECT_GT(printed.at("verification_s").get<double>(), 0.0);  // the timing lives here only
  EXPECT_FALSE(v.contains("seconds"));  // the manifest stays reproducible

  const CmdResult info = run("info '" + out.string() + "'");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(contains(info.out, "verification")) << info.out;
  EXPECT_TRUE(contains(info.out, "300 geometries")) << info.out;
  const CmdResult info_json = run("info --json '" + out.string() + "'");
  ASSERT_EQ(info_json.exit_code, 0) << info_json.err;
  EXPECT_EQ(nlohmann::json::parse(info_json.out).at("manifest").at("verification"), v);
  EXPECT_EQ(run("check '" + out.string() + "'").exit_code, 0);
}

// The same seed draws the same geometries against the same tables: the same figures.
TEST_F(CliBakeVerify, TheSameSeedMeasuresTheSameErrors) {
  REQUIRE_OPENCL();
  ASSERT_EQ(bake(dir_ / "a", "--verify 200").exit_code, 0);
  ASSERT_EQ(bake(dir_ / "b", "--verify 200").exit_code, 0);
  ASSERT_EQ(bake(dir_ / "c", "--verify 200 --verify-seed 8").exit_code, 0);
  auto a = manifest(dir_ / "a").at("verification"), b = manifest(dir_ / "b").at("verification"),
       c = manifest(dir_ / "c").at("verification");
  EXPECT_EQ(a, b);
  EXPECT_NE(a.at("radiance"), c.at("radiance"));  // other geometries, other errors
}

TEST_F(CliBakeVerify, VerifyZeroSkipsIt) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--verify 0").exit_code, 0);
  EXPECT_FALSE(manifest(out).contains("verification"));
  EXPECT_EQ(run("check '" + out.string() + "'").exit_code, 0);
  const CmdResult r = bake(dir_ / "x", "--verify 0 --max-error 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--max-error")) << r.err;
}

// A bake refused by --max-error writes nothing: the good table stays byte for byte, with no
// temporary left beside it; the message names the measured p99 and the limit.
TEST_F(CliBakeVerify, ARefusedBakeLeavesTheExistingTableUntouched) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(bake(out, "--verify 100").exit_code, 0);
  const auto before = snapshot(out);
  const auto around_before = entries(dir_);
  // The small test tables are far from 0.001 % (their p99 is several per cent).
  const CmdResult r = bake(out, "--verify 100 --max-error 0.001 --half");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "p99")) << r.err;
  EXPECT_TRUE(contains(r.err, "--max-error 0.001")) << r.err;
  EXPECT_TRUE(contains(r.err, "nothing was written")) << r.err;
  EXPECT_EQ(snapshot(out), before);
  auto around_after = entries(dir_);
  around_after.erase("stdout");
  around_after.erase("stderr");
  auto expected = around_before;
  expected.erase("stdout");
  expected.erase("stderr");
  EXPECT_EQ(around_after, expected);
  EXPECT_EQ(run("check '" + out.string() + "'").exit_code, 0);
  // A limit the tables meet bakes as usual.
  const CmdResult ok = bake(out, "--verify 100 --max-error 1000");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// The mars preset (docs/atmosphere_format.md) bakes, verifies itself and records its warning.
TEST_F(CliBakeVerify, TheMarsPresetBakesAndVerifiesItself) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "mars";
  const CmdResult r = run("bake -q --preset mars --json --out '" + out.string() + "'" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = manifest(out);
  EXPECT_EQ(m.at("atmosphere").at("name"), "mars");
  EXPECT_EQ(m.at("atmosphere").at("bottom_radius_m").get<double>(), 3389500.0);
  // The dust's optical depth 0.5 over one 11.1 km scale height puts 0.608 into the first of 16
  // quadrature segments of a vertical ray: the bake says so (and the verification measures it).
  ASSERT_TRUE(m.contains("warnings"));
  EXPECT_TRUE(contains(m.at("warnings").dump(), "optically thick atmosphere")) << m.at("warnings");
  const auto& radiance = m.at("verification").at("radiance");
  EXPECT_EQ(radiance.at("count").get<int>(), 100);
  // Measured on these small tables (8x16x8x4, 300 geometries, seeds 300-302): p99 7.7-10.5 %,
  // max 12-22 %; 0.3 leaves 40 % over the largest. The default tables: p99 0.46 %
  // (docs/accuracy.md "Dense and strange atmospheres").
  EXPECT_LE(radiance.at("p99").get<double>(), 0.3) << radiance;
  EXPECT_EQ(run("check '" + out.string() + "'").exit_code, 0);
  // Dust-dominated: a daytime sky 60 deg from the zenith, 90 deg from the sun's azimuth, is
  // redder than blue (the dust's single-scattering albedo falls from 0.97 in red to 0.80 in
  // blue, the CO2 Rayleigh scatters 60-430 times less than the dust): reference r / b = 1.20, where
  // the earth preset's is 0.25.
  const std::string geometry = " --altitude 0 --view-zenith 60 --sun-zenith 30 --azimuth 90";
  for (const auto& [preset, redder] : {std::pair{"mars", true}, std::pair{"earth", false}}) {
    const CmdResult e = run(std::string("eval --preset ") + preset + geometry);
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const auto radiance_rgb = nlohmann::json::parse(e.out).at("radiance");
    EXPECT_EQ(radiance_rgb.at(0).get<double>() > radiance_rgb.at(2).get<double>(), redder) << preset << e.out;
  }
}

}  // namespace
