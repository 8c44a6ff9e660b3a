// The skylut executable as users and their scripts see it: output contracts, round trips,
// and every validation rule as message + exit code with nothing on stdout.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
  EXPECT_EQ(r.out, "earth\nseed\n");
  const CmdResult e = run("preset earth");
  EXPECT_EQ(e.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(e.out)["top_radius_m"], 6460000);
  const CmdResult bad = run("preset mars");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("mars"), std::string::npos);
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

TEST_F(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"--help", "presets --help", "preset --help", "eval --help"}) {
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
       {std::pair{"--altitude 0 --view-zenith 181 --sun-zenith 0 --azimuth 0", "view_zenith_deg"},
        std::pair{"--altitude 0 --view-zenith 0 --sun-zenith -5 --azimuth 0", "sun_zenith_deg"},
        std::pair{"--altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 400", "azimuth_deg"},
        std::pair{"--altitude 0 --view-zenith 0 --sun-zenith 0 --azimuth 0 --tolerance 1",
                  "tolerance"}}) {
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
                                  std::pair{bad_range, std::string("r.csv:4")}}) {
    const CmdResult r = run("eval --preset earth --input '" + p.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  }
  const CmdResult missing = run("eval --preset earth --input '" + (dir_ / "nope.csv").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.csv"), std::string::npos);
}

}  // namespace
