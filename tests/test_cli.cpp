// The skylut executable as users and their scripts see it: output contracts, round trips,
// and every validation rule as message + exit code with nothing on stdout.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {
namespace fs = std::filesystem;

using skylut::test::CmdResult;

class Cli : public skylut::test::CliTest {
 protected:
  // Runs with an atmosphere file and expects rejection naming every string in `needles`.
  void expect_rejected(const std::string& json, std::initializer_list<std::string> needles) {
    const fs::path p = write("atm.json", json);
    const CmdResult r = run("eval --atmosphere '" + p.string() +
                      "' --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0");
    EXPECT_EQ(r.exit_code, 2) << json << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << "partial output: " << r.out;
    EXPECT_NE(r.err.find("atm.json"), std::string::npos) << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << n << " in " << r.err;
  }
};

std::vector<nlohmann::json> lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(nlohmann::json::parse(l));
  return out;
}

TEST_F(Cli, PresetsAreListedAndPrinted) {
  const CmdResult r = run("presets");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "earth\nearth-single\nmars\nseed\n");
  const CmdResult e = run("preset earth");
  EXPECT_EQ(e.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(e.out)["top_radius_m"], 6460000);
  const CmdResult bad = run("preset venus");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("venus"), std::string::npos);
  EXPECT_NE(bad.err.find("earth"), std::string::npos);  // lists the known ones
}

TEST_F(Cli, PresetJsonRoundTripsThroughAtmosphereFile) {
  for (const char* name : {"earth", "seed"}) {
    const fs::path p = write(std::string(name) + ".json", run(std::string("preset ") + name).out);
    const std::string geometry = " --altitude 1500 --view-zenith 85 --sun-zenith 70 --azimuth 40";
    const CmdResult a = run(std::string("eval --preset ") + name + geometry);
    const CmdResult b = run("eval --atmosphere '" + p.string() + "'" + geometry);
    EXPECT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(a.out, b.out) << name;
  }
}

TEST_F(Cli, EvalSingleGeometryContract) {
  const CmdResult r = run("eval --preset earth --altitude 0 --view-zenith 60 --sun-zenith 30 --azimuth 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = lines(r.out);
  ASSERT_EQ(j.size(), 1u);
  for (const char* key : {"altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg",
                          "hits_ground", "transmittance", "rayleigh", "mie", "radiance",
                          "error_estimate"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  EXPECT_EQ(j[0]["view_zenith_deg"], 60.0);
  EXPECT_FALSE(j[0]["hits_ground"].get<bool>());
  for (int c = 0; c < 3; ++c)
    EXPECT_DOUBLE_EQ(j[0]["radiance"][c].get<double>(),
                     j[0]["rayleigh"][c].get<double>() + j[0]["mie"][c].get<double>());
  // A clear-day sky is blue: Rayleigh blue > green > red.
  EXPECT_GT(j[0]["radiance"][2].get<double>(), j[0]["radiance"][0].get<double>());
  EXPECT_LE(j[0]["error_estimate"].get<double>(), 1e-6);
}

// --multiple adds the Monte Carlo fields and keeps the single-scattering ones as they were.
TEST_F(Cli, EvalMultipleAddsTheMonteCarloFields) {
  const std::string geometry = " --altitude 0 --view-zenith 60 --sun-zenith 30 --azimuth 0";
  const CmdResult single = run("eval --preset earth" + geometry);
  const CmdResult r = run("eval -q --preset earth --multiple --paths 4096 --seed 3" + geometry);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = lines(r.out);
  const auto s = lines(single.out);
  ASSERT_EQ(j.size(), 1u);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(j[0]["radiance"], s[0]["radiance"]);  // single scattering's meaning unchanged
  for (const char* key : {"multiple", "multiple_standard_error", "multiple_error_estimate", "total_radiance",
                          "order_radiance", "order_standard_error", "multiple_paths"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  EXPECT_EQ(j[0]["multiple_paths"], 4096);
  for (int c = 0; c < 3; ++c) {
    const double m = j[0]["multiple"][c].get<double>();
    EXPECT_GT(m, 0.0);
    EXPECT_DOUBLE_EQ(j[0]["total_radiance"][c].get<double>(),
                     j[0]["rayleigh"][c].get<double>() + j[0]["mie"][c].get<double>() + m);
  }
  EXPECT_GT(j[0]["multiple_error_estimate"].get<double>(), 0.0);
  const CmdResult bad = run("eval --preset earth --multiple --max-order 1" + geometry);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--max-order"), std::string::npos) << bad.err;
}

// --multiple-scattering: orders without the Rayleigh component (which holds it) is refused, an
// unknown method by name; both before any device is opened or anything is written.
TEST_F(Cli, BakeMultipleScatteringMethodsAreCheckedFirst) {
  const fs::path out = dir_ / "never";
  const CmdResult orders =
      run("bake -q --preset earth --out '" + out.string() + "' --multiple-scattering orders --components mie");
  EXPECT_NE(orders.exit_code, 0);
  EXPECT_NE(orders.err.find("--multiple-scattering orders: the scattering table must hold the Rayleigh component"),
            std::string::npos)
      << orders.err;
  const CmdResult one = run("bake -q --preset earth --out '" + out.string() + "' --multiple-scattering orders --max-orders 1");
  EXPECT_EQ(one.exit_code, 2);
  EXPECT_NE(one.err.find("--max-orders = 1 is out of range; allowed: 2 <= orders <= 64"), std::string::npos) << one.err;
  const CmdResult approx = run("bake -q --preset earth --out '" + out.string() + "' --max-orders 4");
  EXPECT_EQ(approx.exit_code, 2);
  EXPECT_NE(approx.err.find("--max-orders needs --multiple-scattering orders"), std::string::npos) << approx.err;
  // The verification's reference is single scattering: no radiance bound on tables that hold more.
  for (const char* bound : {" --max-error 5", " --error-budget 5"}) {
    const CmdResult r = run("bake -q --preset earth --out '" + out.string() + "' --multiple-scattering approx" + bound);
    EXPECT_EQ(r.exit_code, 2) << bound;
    EXPECT_NE(r.err.find("the bake verifies the radiance against single scattering"), std::string::npos) << r.err;
  }
  const CmdResult bogus = run("bake -q --preset earth --out '" + out.string() + "' --multiple-scattering full");
  EXPECT_NE(bogus.exit_code, 0);
  EXPECT_NE(bogus.err.find("--multiple-scattering full: not a method; allowed: orders, approx, none"), std::string::npos)
      << bogus.err;
  EXPECT_FALSE(fs::exists(out));
}

// Multiple scattering is a component of its own (docs/lut_format.md "Multiple scattering"): the
// Rayleigh and Mie files of an approx bake are those of a single-scattering bake, pixel for pixel,
// so the verification checks them against its single-scattering reference; the multiple
// component (scattering_multiple.exr, with its method) is listed beside them.
TEST_F(Cli, BakeWithMultipleScatteringKeepsSingleScatteringApartAndVerifiesIt) {
  const fs::path out = dir_ / "approx", single = dir_ / "single";
  const CmdResult r = run("bake -q --preset earth --multiple-scattering approx --verify 200 --out '" + out.string() + "'");
  if (r.exit_code == 1 && r.err.find("OpenCL") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CmdResult s = run("bake -q --preset earth --verify 0 --out '" + single.string() + "'");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  auto manifest = [](const fs::path& dir) {
    std::ifstream in(dir / "skylut.json");
    return nlohmann::json::parse(in);
  };
  const auto m = manifest(out), m1 = manifest(single);
  EXPECT_EQ(m.at("skylut_manifest_version"), 3);
  const auto& tables = m.at("tables");
  for (const char* component : {"scattering_rayleigh", "scattering_mie"})
    EXPECT_EQ(tables.at(component).at("content_hash"), m1.at("tables").at(component).at("content_hash")) << component;
  ASSERT_TRUE(tables.contains("scattering_multiple"));
  EXPECT_EQ(tables.at("scattering_multiple").at("components"), "multiple");
  EXPECT_EQ(tables.at("scattering_multiple").at("multiple_scattering"), "approx");
  EXPECT_FALSE(tables.at("scattering_rayleigh").contains("multiple_scattering"));
  EXPECT_FALSE(m1.at("tables").contains("scattering_multiple"));
  const auto& v = m.at("verification");
  EXPECT_EQ(v.at("samples"), 200);
  EXPECT_TRUE(v.contains("transmittance"));
  EXPECT_TRUE(v.contains("radiance"));
  EXPECT_TRUE(v.contains("radiance_sun_up"));
  // The tables the CLI checks and loads: the manifest, the three scattering files together.
  EXPECT_EQ(run("check '" + out.string() + "'").exit_code, 0);
}

TEST_F(Cli, EvalBatchFromCsvKeepsOrder) {
  const fs::path csv = write("g.csv",
                             "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n"
                             "0,0,0,0\n# a comment\n1000,95,80,10\n200000,180,30,0\n");
  const CmdResult r = run("eval --preset seed --quiet --input '" + csv.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = lines(r.out);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[1]["altitude_m"], 1000.0);
  EXPECT_TRUE(j[1]["hits_ground"].get<bool>());
  EXPECT_TRUE(j[2]["hits_ground"].get<bool>());
  EXPECT_EQ(j[0]["sun_zenith_deg"], 0.0);
}

// `skylut irradiance`: the contract's fields; direct sun = E T_sun cos(sun zenith) with T_sun
// from `eval` (the same reference: equal to rounding, 1e-12); and a closed form: a surface on
// the ground facing down sees only the ground at distance 0 (transmittance 1, no air), so its
// sky irradiance is albedo / pi x (E T_sun mu_s) x pi = albedo x the sun on a horizontal ground
// (the rule integrates a constant to 1e-12: tests/test_sky_irradiance.cpp).
TEST_F(Cli, IrradianceContract) {
  const CmdResult up = run("irradiance -q --preset earth --sun-zenith 30");
  ASSERT_EQ(up.exit_code, 0) << up.err;
  const auto j = lines(up.out);
  ASSERT_EQ(j.size(), 1u);
  for (const char* key : {"altitude_m", "sun_zenith_deg", "normal_zenith_deg", "normal_azimuth_deg", "sky_irradiance",
                          "sun_irradiance", "surface_irradiance", "error_estimate", "converged", "zenith_nodes",
                          "azimuth_nodes"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  EXPECT_TRUE(j[0]["converged"].get<bool>());
  EXPECT_LE(j[0]["error_estimate"].get<double>(), 2e-4);
  const CmdResult sun = run("eval -q --preset earth --altitude 0 --view-zenith 30 --sun-zenith 30 --azimuth 0");
  ASSERT_EQ(sun.exit_code, 0) << sun.err;
  const auto t = lines(sun.out)[0]["transmittance"];
  const double cos30 = std::cos(30.0 * std::numbers::pi / 180.0);
  const auto albedo = nlohmann::json::parse(run("preset earth").out)["ground_albedo"];
  const CmdResult down = run("irradiance -q --preset earth --sun-zenith 30 --normal-zenith 180");
  ASSERT_EQ(down.exit_code, 0) << down.err;
  const auto d = lines(down.out)[0];
  for (int c = 0; c < 3; ++c) {
    const double e_sun = t[c].get<double>() * cos30;  // the earth preset's E is 1
    EXPECT_NEAR(j[0]["sun_irradiance"][c].get<double>(), e_sun, 1e-12);
    EXPECT_DOUBLE_EQ(j[0]["surface_irradiance"][c].get<double>(),
                     j[0]["sky_irradiance"][c].get<double>() + j[0]["sun_irradiance"][c].get<double>());
    EXPECT_NEAR(d["sky_irradiance"][c].get<double>(), albedo[c].get<double>() * e_sun, 1e-12);
    EXPECT_EQ(d["sun_irradiance"][c].get<double>(), 0.0);
  }
  // A clear sky's light is blue.
  EXPECT_GT(j[0]["sky_irradiance"][2].get<double>(), j[0]["sky_irradiance"][0].get<double>());
  const CmdResult bad = run("irradiance -q --preset earth --sun-zenith 30 --normal-zenith 181");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(skylut::test::contains(bad.err, "--normal-zenith = 181 is out of range; allowed: 0 to 180")) << bad.err;
  EXPECT_EQ(bad.out, "");
}

// --multiple adds the Monte Carlo fields and keeps the single-scattering ones as they were; a
// surface that sees the ground is refused (its ground reflections would be counted twice).
TEST_F(Cli, IrradianceMultipleAddsTheMonteCarloFields) {
  const CmdResult single = run("irradiance -q --preset earth --sun-zenith 30");
  const CmdResult r = run("irradiance -q --preset earth --sun-zenith 30 --multiple --paths 64");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = lines(r.out)[0], s = lines(single.out)[0];
  EXPECT_EQ(j["sky_irradiance"], s["sky_irradiance"]);
  EXPECT_EQ(j["multiple_paths_per_node"].get<long>(), 64);
  EXPECT_EQ(j["multiple_nodes"].get<int>(), 512);  // 16 x 32, facing up: one piece
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(j["multiple_sky_irradiance"][c].get<double>(), 0.0);
    EXPECT_GT(j["multiple_standard_error"][c].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(j["total_sky_irradiance"][c].get<double>(),
                     j["sky_irradiance"][c].get<double>() + j["multiple_sky_irradiance"][c].get<double>());
  }
  const CmdResult wall = run("irradiance -q --preset earth --sun-zenith 30 --normal-zenith 90 --multiple --paths 64");
  EXPECT_EQ(wall.exit_code, 2);
  EXPECT_TRUE(skylut::test::contains(wall.err, "sees the ground")) << wall.err;
}

TEST_F(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"--help", "presets --help", "preset --help", "eval --help", "irradiance --help"}) {
    const CmdResult r = run(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
  const CmdResult eval = run("eval --help");
  for (const char* opt : {"--preset", "--atmosphere", "--altitude", "--view-zenith",
                          "--sun-zenith", "--azimuth", "--input", "--tolerance"})
    EXPECT_NE(eval.out.find(opt), std::string::npos) << opt;
}

// --- validation rules, through the CLI -------------------------------------------------------
const std::string kValid = R"({ "bottom_radius_m": 6360000, "top_radius_m": 6460000,
  "rayleigh": { "scattering_per_m": [5.802e-6, 13.558e-6, 33.1e-6],
                "density": { "type": "exponential", "scale_height_m": 8000 } },
  "mie": { "scattering_per_m": [3.996e-6, 3.996e-6, 3.996e-6],
           "extinction_per_m": [4.440e-6, 4.440e-6, 4.440e-6],
           "density": { "type": "exponential", "scale_height_m": 1200 },
           "phase": { "type": "cornette-shanks", "g": 0.8 } } })";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST_F(Cli, ValidAtmosphereFileIsAccepted) {
  const fs::path p = write("ok.json", kValid);
  const CmdResult r = run("eval --atmosphere '" + p.string() +
                    "' --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(Cli, RejectsMissingOrNonPositiveRadii) {
  expect_rejected(replace(kValid, R"("bottom_radius_m": 6360000,)", ""), {"bottom_radius_m"});
  expect_rejected(replace(kValid, "6360000", "-1"), {"bottom_radius_m", "-1"});
  expect_rejected(replace(kValid, "6360000", "0"), {"bottom_radius_m", "0"});
}

TEST_F(Cli, RejectsTopNotAboveBottom) {
  expect_rejected(replace(kValid, "6460000", "6360000"), {"top_radius_m", "6360000"});
  expect_rejected(replace(kValid, "6460000", "6000000"), {"top_radius_m", "6000000"});
}

TEST_F(Cli, RejectsNegativeAndNonFiniteCoefficients) {
  expect_rejected(replace(kValid, "33.1e-6", "-33.1e-6"), {"rayleigh.scattering_per_m[2]"});
  expect_rejected(replace(kValid, "33.1e-6", "1e999"), {"rayleigh.scattering_per_m[2]"});
}

TEST_F(Cli, RejectsExtinctionBelowScattering) {
  expect_rejected(replace(kValid, "[4.440e-6, 4.440e-6, 4.440e-6]", "[4.440e-6, 3e-6, 4.440e-6]"),
                  {"mie.extinction_per_m[1]"});
}

TEST_F(Cli, RejectsAsymmetryOutsideOpenUnitInterval) {
  for (const char* g : {"1", "-1", "1.5"})
    expect_rejected(replace(kValid, R"("g": 0.8)", std::string(R"("g": )") + g), {"mie.phase.g"});
}

TEST_F(Cli, RejectsWrongTypes) {
  expect_rejected(replace(kValid, "6460000", R"("6460000")"), {"top_radius_m"});
  expect_rejected(replace(kValid, "[5.802e-6, 13.558e-6, 33.1e-6]", "[5.802e-6, 13.558e-6]"),
                  {"rayleigh.scattering_per_m"});
  expect_rejected(replace(kValid, R"("type": "exponential", "scale_height_m": 8000)",
                          R"("type": "linear", "scale_height_m": 8000)"),
                  {"rayleigh.density.type", "linear"});
}

TEST_F(Cli, RejectsUnknownFields) {
  expect_rejected(replace(kValid, R"("scale_height_m": 8000)", R"("scale_heigth_m": 8000)"),
                  {"rayleigh.density.scale_heigth_m"});
  expect_rejected(replace(kValid, R"("top_radius_m")", R"("top_radius": 1, "top_radius_m")"),
                  {"top_radius"});
}

TEST_F(Cli, RejectsMalformedJsonWithLineAndColumn) {
  // Line 2 loses the comma after the radius: the parser stops at the next key.
  const std::string broken = "{ \"bottom_radius_m\": 6360000,\n  \"top_radius_m\": 6460000\n"
                             "  \"rayleigh\": {} }";
  expect_rejected(broken, {"atm.json:3:"});
}

TEST_F(Cli, RejectsBadGeometryAndTolerance) {
  for (const auto& [args, needle] :
       {std::pair{"--altitude 0 --view-zenith 181 --sun-zenith 0 --azimuth 0", "--view-zenith 181: must be in [0, 180]"},
        std::pair{"--altitude 0 --view-zenith 0 --sun-zenith -5 --azimuth 0", "--sun-zenith -5: must be in [0, 180]"},
        std::pair{"--altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 400", "--azimuth 400: must be in [-360, 360]"},
        std::pair{"--altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0 --tolerance 1",
                  "--tolerance 1: must be in [1e-12, 0.1]"}}) {
    const CmdResult r = run(std::string("eval --preset earth ") + args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_TRUE(r.out.empty());
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  }
  const CmdResult none = run("eval --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("--preset"), std::string::npos);
  const CmdResult partial = run("eval --preset earth --altitude 0 --view-zenith 0");
  EXPECT_NE(partial.exit_code, 0);
  EXPECT_TRUE(partial.out.empty());
}

TEST_F(Cli, RejectsBadCsvWithoutPartialOutput) {
  const std::string header = "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n";
  const fs::path bad_header = write("h.csv", "altitude,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,0,0,0\n");
  const fs::path bad_value = write("v.csv", header + "0,0,0,0\n10,abc,0,0\n");
  const fs::path bad_range = write("r.csv", header + "0,0,0,0\n0,0,0,0\n0,0,190,0\n");
  for (const auto& [p, needle] : {std::pair{bad_header, std::string("h.csv:1")},
                                  std::pair{bad_value, std::string("v.csv:3")},
                                  std::pair{bad_range, std::string("r.csv:4: column 3 (sun_zenith_deg) 190: must be in [0, 180]")}}) {
    const CmdResult r = run("eval --preset earth --input '" + p.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  }
  const CmdResult missing = run("eval --preset earth --input '" + (dir_ / "nope.csv").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.csv"), std::string::npos);
}

// --- usage errors: exit 2, the word as typed, the closest valid one, where --help is ----------
TEST_F(Cli, UnknownCommandSuggestsTheClosest) {
  const CmdResult r = run("rendr --preset earth");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(skylut::test::contains(r.err, "skylut: unknown command 'rendr'; did you mean 'render'?")) << r.err;
  EXPECT_TRUE(skylut::test::contains(r.err, "skylut --help")) << r.err;
  // Nothing close: no suggestion, still the word as typed.
  const CmdResult far = run("xyzzy");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_TRUE(skylut::test::contains(far.err, "skylut: unknown command 'xyzzy'\n")) << far.err;
  const CmdResult none = run("");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(skylut::test::contains(none.err, "a command is required")) << none.err;
}

TEST_F(Cli, UnknownOptionIsNamedBeforeTheRulesItBreaks) {
  // --view-zenit leaves --altitude without its partner: the typo is what gets reported.
  const CmdResult r = run("eval --preset earth --altitude 0 --view-zenit 10 --sun-zenith 0 --azimuth 0");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(skylut::test::contains(
      r.err, "skylut eval: unknown option '--view-zenit'; did you mean '--view-zenith'?"))
      << r.err;
  EXPECT_TRUE(skylut::test::contains(r.err, "skylut eval --help")) << r.err;
  EXPECT_FALSE(skylut::test::contains(r.err, "requires")) << r.err;
  // A swap of two letters, with its value, or joined by '='.
  for (const char* args : {"bake --preset earth --out x --sampels 16", "bake --preset earth --out x --sampels=16"}) {
    const CmdResult b = run(args);
    EXPECT_EQ(b.exit_code, 2) << args;
    EXPECT_TRUE(skylut::test::contains(b.err, "skylut bake: unknown option '--sampels'; did you mean '--samples'?"))
        << args << ": " << b.err;
  }
  const CmdResult top = run("--verison");
  EXPECT_EQ(top.exit_code, 2);
  EXPECT_TRUE(skylut::test::contains(top.err, "skylut: unknown option '--verison'; did you mean '--version'?"))
      << top.err;
}

TEST_F(Cli, MissingValueRequiredOptionWrongTypeAndStrayWordExit2) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"bake --preset earth --out", "skylut bake: option '--out' needs a value"},
           {"accuracy", "skylut accuracy: --lut is required"},
           {"render --preset earth --out x.png --width abc --height 4 --projection fisheye --camera-altitude 0 "
            "--sun-zenith 0",
            "skylut render: --width abc: not an integer"},
           {"eval --preset earth --altitude 0 --view-zenith north --sun-zenith 0 --azimuth 0",
            "skylut eval: --view-zenith north: not a number"},
           {"eval --preset earth --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0 extra",
            "skylut eval: unexpected argument 'extra'"},
           {"eval --preset earth --preset seed --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0",
            "skylut eval: option '--preset' given 2 times; give it once"}}) {
    const CmdResult r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << ": " << r.out;
    EXPECT_TRUE(skylut::test::contains(r.err, c.message)) << c.args << ": " << r.err;
    EXPECT_TRUE(skylut::test::contains(r.err, "--help")) << c.args << ": " << r.err;
  }
}

TEST_F(Cli, CorrectCommandsParseAsBefore) {
  // Help and version still exit 0 on stdout; the same geometry through flags and a CSV agrees.
  const CmdResult version = run("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_TRUE(skylut::test::contains(version.out, "skylut ")) << version.out;
  const CmdResult help = run("render --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(skylut::test::contains(help.out, "--view-zenith")) << help.out;
  const CmdResult flags = run("eval --preset seed -q --altitude 10 --view-zenith 80 --sun-zenith 30 --azimuth 5");
  const fs::path csv = write("g.csv", "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n10,80,30,5\n");
  const CmdResult batch = run("eval --preset seed -q --input '" + csv.string() + "'");
  ASSERT_EQ(flags.exit_code, 0) << flags.err;
  EXPECT_EQ(flags.out, batch.out);
}

// Range errors in every command: the flag as typed, the value, the interval.
TEST_F(Cli, RangeErrorsNameTheFlagAsTyped) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"eval --preset earth --altitude 0 --view-zenith 200 --sun-zenith 0 --azimuth 0",
            "skylut: error: --view-zenith 200: must be in [0, 180]"},
           {"render --preset earth --out '" + (dir_ / "x.png").string() +
                "' --width 4 --height 4 --projection fisheye --camera-altitude 0 --sun-zenith 0 --view-zenith 200",
            "skylut: error: --view-zenith 200: must be in [0, 180]"},
           {"geometry-set --preset earth --max-sun-zenith 200", "skylut: error: --max-sun-zenith 200: must be in [0, 180]"},
           {"bake --preset earth --out '" + (dir_ / "never").string() + "' --sun-zenith 200",
            "skylut: error: --sun-zenith 200: must be in [0, 180]"},
           {"bake --preset earth --out '" + (dir_ / "never").string() + "' --altitude-range 0,1e9",
            "skylut: error: --altitude-range 0,1e9: must lie within [0, 100000] m"}}) {
    const CmdResult r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_TRUE(skylut::test::contains(r.err, c.message)) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

// Values CLI11 would read as something else than what was typed: an empty string (0 or the
// default), hexadecimal or leading-zero octal integers (strtoll base 0), -1 for a count
// (wrapped to 2^64 - 1, then "vector::reserve"). Each is refused, exit 2, naming the option.
TEST_F(Cli, EmptyNonDecimalAndNegativeCountValuesAreRefused) {
  const std::string geometry = " --view-zenith 0 --sun-zenith 0 --azimuth 0";
  const std::string out = " --out '" + (dir_ / "never").string() + "'";
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"eval --preset earth --altitude ''" + geometry, "--altitude: an empty value; expected a number"},
           {"eval --preset earth --altitude 0x10" + geometry, "--altitude: 0x10 is hexadecimal"},
           {"eval --preset earth --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0 --threads ''",
            "--threads: an empty value; expected a whole number"},
           {"eval --preset earth --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0 --threads 0x10",
            "--threads: 0x10 is not a whole number"},
           {"bake --preset earth" + out + " --samples ''", "--samples: an empty value"},
           {"bake --preset earth" + out + " --samples 0x10", "--samples: 0x10 is not"},
           {"bake --preset earth" + out + " --samples 010", "--samples: 010 is not"},
           {"bake --preset earth" + out + " --size-transmittance ''", "--size-transmittance: an empty value"},
           {"bake --preset earth" + out + " --device ''", "--device: an empty value"},
           {"geometry-set --preset earth --count -1", "--count: -1 is outside [1, 10000000]"},
           {"geometry-set --preset earth --count 10000001", "--count: 10000001 is outside [1, 10000000]"},
           {"geometry-set --preset earth --count 0x10", "--count: 0x10 is not"},
           {"accuracy --lut '" + dir_.string() + "' --count -1", "--count: -1 is outside [1, 10000000]"}}) {
    const CmdResult r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << ": " << r.out;
    EXPECT_TRUE(skylut::test::contains(r.err, c.message)) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "never"));
  // Decimal forms still parse: a signed float, a plain count.
  const CmdResult ok = run("eval --preset seed -q --altitude -0.0 --view-zenith +80 --sun-zenith 3e1 --azimuth 0 "
                           "--threads 1");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const CmdResult set = run("geometry-set --preset seed --count 3");
  EXPECT_EQ(set.exit_code, 0) << set.err;
  EXPECT_EQ(std::count(set.out.begin(), set.out.end(), '\n'), 4) << set.out;
}

// Inputs a hostile or mistaken path could make endless or huge: only regular files are read,
// each JSON file at most 1 MiB (kMaxJsonFileBytes, text_file.hpp), name and description at most
// 64 KiB, no NUL byte (nlohmann stops at one and would accept "earth.json\0junk"). A FIFO with
// no writer would block an ordinary open: `timeout 20` turns such a hang into a failure.
TEST_F(Cli, InputFilesAreRegularBoundedAndFreeOfNul) {
  const std::string geometry = " --altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0";
  const std::string earth = run("preset earth").out;
  ASSERT_FALSE(earth.empty());
  // The NUL byte follows the preset's last line: "nul.json:LINE:1".
  const std::string nul_at = "nul.json:" + std::to_string(std::count(earth.begin(), earth.end(), '\n') + 1) + ":1: a NUL byte";
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path nul = write("nul.json", earth + std::string(1, '\0') + "junk");
  const fs::path big = write("big.json", earth + std::string((std::size_t{1} << 20) + 1 - earth.size(), ' '));
  nlohmann::json long_description = nlohmann::json::parse(earth);
  long_description["description"] = std::string((std::size_t{64} << 10) + 1, 'x');
  const fs::path described = write("described.json", long_description.dump());
  const fs::path csv_nul = write("nul.csv", "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,0,0," +
                                                std::string(1, '\0') + "1\n");
  const fs::path csv_long = write("long.csv", "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n" +
                                                  std::string(2000, '0') + ",0,0,0\n");
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"eval --atmosphere /dev/zero" + geometry, "/dev/zero: the atmosphere file is a character device, not a regular file"},
           {"eval --atmosphere '" + fifo.string() + "'" + geometry, "fifo: the atmosphere file is a FIFO, not a regular file"},
           {"eval --atmosphere '" + nul.string() + "'" + geometry, nul_at},
           {"eval --atmosphere '" + big.string() + "'" + geometry, "big.json: the atmosphere file is 1048577 bytes; at most 1048576"},
           {"eval --atmosphere '" + described.string() + "'" + geometry, "description is 65537 bytes long; allowed: at most 65536"},
           {"eval --preset earth --input /dev/zero", "/dev/zero: not a regular file"},
           {"eval --preset earth --input '" + fifo.string() + "'", "fifo: not a regular file"},
           {"eval --preset earth --input '" + csv_nul.string() + "'", "nul.csv:2: a NUL byte at column 7"},
           {"eval --preset earth --input '" + csv_long.string() + "'", "long.csv:2: line longer than 1024 bytes"},
           {"bake --preset earth --out '" + (dir_ / "never").string() + "' --profile '" + fifo.string() + "'",
            "fifo: the profile file is a FIFO, not a regular file"},
           {"profile '" + nul.string() + "'", nul_at},
           {"profile '" + big.string() + "'", "big.json: the profile file is 1048577 bytes; at most 1048576"},
           {"check '" + dir_.string() + "'", "skylut.json: the manifest is a FIFO"},
           {"info '" + dir_.string() + "'", "skylut.json: the manifest is a FIFO"},
           {"eval --lut '" + dir_.string() + "'" + geometry, "skylut.json: the manifest is a FIFO"}}) {
    if (c.args.rfind("check", 0) == 0 && !fs::exists(dir_ / "skylut.json")) {
      ASSERT_EQ(::mkfifo((dir_ / "skylut.json").c_str(), 0600), 0);  // dir_: a "baked directory"
    }
    const CmdResult r = run_shell("timeout 20 '" + std::string(SKYLUT_EXE) + "' " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_TRUE(skylut::test::contains(r.err, c.message)) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "never"));
  // At the limits exactly, the same inputs are accepted.
  const fs::path at_limit = write("limit.json", earth + std::string((std::size_t{1} << 20) - earth.size(), ' '));
  long_description["description"] = std::string(std::size_t{64} << 10, 'x');
  const fs::path described_ok = write("described_ok.json", long_description.dump());
  for (const fs::path& p : {at_limit, described_ok}) {
    const CmdResult r = run("eval -q --atmosphere '" + p.string() + "'" + geometry);
    EXPECT_EQ(r.exit_code, 0) << p << ": " << r.err;
  }
}

// Peak resident memory (KiB) of `command` and the processes it waited for (wait4's rusage).
long peak_rss_kib(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", (command + " >/dev/null 2>&1 </dev/null").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return -1;
  return usage.ru_maxrss;
}

// `eval --input` writes chunk by chunk: 60,000 rows peak within 16 MiB of a 3-row run. The
// bound: one chunk of 4096 rows is about 4 MiB (an output line is about 420 bytes, its JSON
// object and sample a few hundred more), taken 4 times. Measured here: 3 rows 11.4 MiB,
// 60,000 rows 14.3 MiB; buffered (before streaming) 60,000 rows took 58 MiB.
TEST_F(Cli, EvalInputIsStreamedInChunks) {
  const std::string exe = "'" + std::string(SKYLUT_EXE) + "'";
  const CmdResult set = run("geometry-set --preset seed --count 60000");
  ASSERT_EQ(set.exit_code, 0) << set.err;
  const fs::path csv = write("set.csv", set.out);
  std::string head;
  {
    std::ifstream in(csv);
    for (int i = 0; i < 4; ++i) {
      std::string line;
      std::getline(in, line);
      head += line + "\n";
    }
  }
  const fs::path small = write("small.csv", head);
  const std::string eval = exe + " eval --preset seed -q --tolerance 0.1 --threads 2 --input ";
  const long base = peak_rss_kib(eval + "'" + small.string() + "'");
  const long many = peak_rss_kib(eval + "'" + csv.string() + "'");
  ASSERT_GT(base, 0);
  ASSERT_GT(many, 0);
  EXPECT_LT(many, base + 16 * 1024) << "3 rows: " << base << " KiB, 60000 rows: " << many << " KiB";

  // A bad row after the first chunk still leaves stdout empty: every row is validated first.
  std::string text = skylut::test::slurp(csv);
  text += "0,0,190,0\n";
  write("bad.csv", text);
  const CmdResult r = run("eval --preset seed -q --tolerance 0.1 --input '" + (dir_ / "bad.csv").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
  EXPECT_TRUE(skylut::test::contains(r.err, "bad.csv:60002: column 3 (sun_zenith_deg) 190")) << r.err;
}

}  // namespace
