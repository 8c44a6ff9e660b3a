// `skylut bake`, `devices`, `info`, `check`, `accuracy` and `eval --lut` as users and their
// scripts see them: output contracts, reproducibility, atomicity of failed bakes, and every
// rejected option as message + exit code. Tables are tiny (a bake takes well under a second);
// tests that bake skip when `skylut devices` finds no OpenCL device.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::entries;
using skylut::test::opencl_available;
using skylut::test::snapshot;

using skylut::test::CmdResult;
using skylut::test::shell;
using skylut::test::slurp;

const std::string& kSmall = skylut::test::kSmallBake;
const std::string kGeometry = " --altitude 0 --view-zenith 60 --sun-zenith 30 --azimuth 0";
const std::set<std::string> kFullDirectory = {"scattering_mie.exr", "scattering_rayleigh.exr", "skylut.json",
                                               "transmittance.exr"};

using skylut::test::contains;

class CliBake : public skylut::test::CliTest {
 protected:
  // A small earth bake into dir_/name; asserts success.
  fs::path bake(const std::string& name, const std::string& extra = "") {
    const fs::path out = dir_ / name;
    const CmdResult r = run("bake --preset earth -q --out '" + out.string() + "'" + kSmall + extra);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }
  CmdResult check(const fs::path& dir) { return run("check '" + dir.string() + "'"); }
};

nlohmann::json parse_single_line(const std::string& text) {
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_EQ(text.back(), '\n');
  return nlohmann::json::parse(text);
}

// --- bake: outputs ---------------------------------------------------------------------------

TEST_F(CliBake, BakeWritesAValidDirectoryThatInfoDescribes) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  const CmdResult r = run("bake --preset earth --out '" + out.string() + "'" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "without --json nothing goes to stdout: " << r.out;
  EXPECT_EQ(entries(out), kFullDirectory);

  const CmdResult c = check(out);
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(contains(c.out, "valid")) << c.out;

  const CmdResult info = run("info '" + out.string() + "' --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["kind"], "directory");
  ASSERT_TRUE(j["tables"].contains("transmittance")) << info.out;
  ASSERT_TRUE(j["tables"].contains("scattering_rayleigh")) << info.out;
  ASSERT_TRUE(j["tables"].contains("scattering_mie")) << info.out;
  const auto& t = j["tables"]["transmittance"];
  EXPECT_EQ(t["table"], "transmittance");
  EXPECT_EQ(t["size_mu"], 64);
  EXPECT_EQ(t["size_r"], 16);
  EXPECT_EQ(t["width"], 64);
  EXPECT_EQ(t["height"], 16);
  EXPECT_EQ(t["samples"], 32);
  EXPECT_EQ(t["channels"],
            nlohmann::json::array({"R", "G", "B"}));
  const auto& s = j["tables"]["scattering_rayleigh"];
  EXPECT_EQ(s["table"], "scattering");
  EXPECT_EQ(s["size_r"], 8);
  EXPECT_EQ(s["size_mu"], 16);
  EXPECT_EQ(s["size_mu_s"], 8);
  EXPECT_EQ(s["size_nu"], 4);
  EXPECT_EQ(s["width"], 4 * 8);
  EXPECT_EQ(s["height"], 8 * 16);
  EXPECT_EQ(s["samples"], 16);
  const auto& m = j["manifest"]["tables"];
  EXPECT_EQ(m["transmittance"]["sizes"], (nlohmann::json{{"r", 16}, {"mu", 64}}));
  EXPECT_EQ(m["scattering_rayleigh"]["sizes"], (nlohmann::json{{"r", 8}, {"mu", 16}, {"mu_s", 8}, {"nu", 4}}));
  EXPECT_EQ(m["scattering_mie"]["sizes"], m["scattering_rayleigh"]["sizes"]);
  EXPECT_EQ(m["scattering_rayleigh"]["components"], "rayleigh");
  EXPECT_EQ(m["scattering_mie"]["components"], "mie");

  const CmdResult table = run("info '" + (out / "scattering_mie.exr").string() + "' --json");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const auto tj = nlohmann::json::parse(table.out);
  EXPECT_EQ(tj["table"], "scattering");
  EXPECT_EQ(tj["size_r"], 8);
  EXPECT_EQ(tj["size_mu"], 16);
  EXPECT_EQ(tj["size_mu_s"], 8);
  EXPECT_EQ(tj["size_nu"], 4);
  EXPECT_EQ(tj["schema_version"], 3);
  EXPECT_EQ(tj["components"], "mie");
  EXPECT_EQ(tj["channels"], nlohmann::json::array({"R", "G", "B"}));

  const CmdResult text = run("info '" + out.string() + "'");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "transmittance.exr")) << text.out;
  EXPECT_TRUE(contains(text.out, "scattering_rayleigh.exr")) << text.out;
  EXPECT_TRUE(contains(text.out, "scattering_mie.exr")) << text.out;

  // The metadata is plain EXR header attributes: other tools see it.
  if (std::system("command -v oiiotool >/dev/null 2>&1") == 0) {
    const CmdResult oiio = run_shell("oiiotool --info -v '" + (out / "transmittance.exr").string() + "'");
    EXPECT_EQ(oiio.exit_code, 0) << oiio.err;
    EXPECT_TRUE(contains(oiio.out, "skylut:schema_version")) << oiio.out;
    EXPECT_TRUE(contains(oiio.out, "skylut:content_hash")) << oiio.out;
  } else {
    std::printf("[   NOTE   ] oiiotool not found: EXR attribute check by another tool skipped\n");
  }
}

TEST_F(CliBake, JsonTimingsOnStdoutProgressOnStderr) {
  REQUIRE_OPENCL();
  const CmdResult r = run("bake --preset earth --json --out '" + (dir_ / "a").string() + "'" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = parse_single_line(r.out);
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"bake_kernel_s", "wall_s", "build_s", "transmittance_kernel_s",
                          "scattering_kernel_s"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key << " in " << r.out;
    EXPECT_GE(j[key].get<double>(), 0.0) << key;
  }
  ASSERT_TRUE(j.contains("device") && j["device"].is_string()) << r.out;
  EXPECT_FALSE(j["device"].get<std::string>().empty());
  EXPECT_EQ(j["out"], (dir_ / "a").string());
  EXPECT_NEAR(j["bake_kernel_s"].get<double>(),
              j["transmittance_kernel_s"].get<double>() + j["scattering_kernel_s"].get<double>(),
              1e-12);
  EXPECT_TRUE(contains(r.err, "bake: transmittance")) << r.err;
  EXPECT_TRUE(contains(r.err, "bake: scattering")) << r.err;
  EXPECT_TRUE(contains(r.err, "bake: wrote")) << r.err;

  for (const char* quiet : {" -q", " --quiet"}) {
    const CmdResult q = run(std::string("bake --preset earth --json") + quiet + " --out '" +
                            (dir_ / "b").string() + "'" + kSmall);
    ASSERT_EQ(q.exit_code, 0) << q.err;
    EXPECT_TRUE(q.err.empty()) << quiet << " leaves stderr empty: " << q.err;
    EXPECT_TRUE(parse_single_line(q.out).contains("wall_s"));
  }
}

TEST_F(CliBake, IdenticalInputGivesByteIdenticalFiles) {
  REQUIRE_OPENCL();
  const fs::path a = bake("a"), b = bake("b");
  ASSERT_EQ(entries(a), kFullDirectory);
  ASSERT_EQ(entries(b), kFullDirectory);
  for (const auto& name : kFullDirectory) {
    const std::string x = slurp(a / name), y = slurp(b / name);
    EXPECT_FALSE(x.empty()) << name;
    EXPECT_TRUE(x == y) << name << " differs between two identical bakes";
  }
}

TEST_F(CliBake, TablesOptionWritesOnlyTheListedTables) {
  REQUIRE_OPENCL();
  const fs::path out = bake("t", " --tables transmittance");
  EXPECT_EQ(entries(out), (std::set<std::string>{"skylut.json", "transmittance.exr"}));
  const auto manifest = nlohmann::json::parse(slurp(out / "skylut.json"));
  ASSERT_TRUE(manifest["tables"].is_object());
  EXPECT_EQ(manifest["tables"].size(), 1u) << manifest.dump();
  EXPECT_TRUE(manifest["tables"].contains("transmittance"));
  const CmdResult c = check(out);
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(contains(c.out, "valid")) << c.out;

  // Only the tables that exist are sampled.
  const CmdResult e = run("eval --lut '" + out.string() + "'" + kGeometry);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto j = parse_single_line(e.out);
  EXPECT_TRUE(j.contains("lut_transmittance"));
  EXPECT_TRUE(j.contains("lut_transmittance_rel_error"));
  EXPECT_FALSE(j.contains("lut_radiance"));
  EXPECT_FALSE(j.contains("lut_rel_error"));
}

// --- bake: failures never damage a good directory --------------------------------------------

TEST_F(CliBake, FailedBakeLeavesExistingTablesUntouched) {
  REQUIRE_OPENCL();
  const fs::path good = bake("good");
  ASSERT_EQ(entries(good), kFullDirectory);
  const auto before = snapshot(good);

  std::string negative = run("preset earth").out;
  const auto at = negative.find("33.1e-6");
  ASSERT_NE(at, std::string::npos) << negative;
  negative.replace(at, 7, "-33.1e-6");
  const fs::path bad_atmosphere = write("negative.json", negative);
  const fs::path plain_file = write("plainfile", "not a directory\n");

  struct Case {
    std::string what, args;
    std::vector<std::string> needles;
  };
  const std::string into = " --out '" + good.string() + "'" + kSmall;
  const std::vector<Case> cases = {
      {"bad atmosphere file", "bake -q --atmosphere '" + bad_atmosphere.string() + "'" + into,
       {"negative.json", "rayleigh.scattering_per_m[2]"}},
      {"odd scattering MU", "bake -q --preset earth --out '" + good.string() +
                                "' --size-scattering 8x15x8x4",
       {"--size-scattering", "15", "even"}},
      {"output parent is a regular file",
       "bake -q --preset earth --out '" + (plain_file / "sub").string() + "'" + kSmall,
       {"plainfile"}},
      {"partial bake of another atmosphere",
       "bake -q --preset seed --tables transmittance" + into,
       {"scattering_rayleigh.exr", "another atmosphere"}},
  };
  for (const Case& c : cases) {
    const CmdResult r = run(c.args);
    EXPECT_NE(r.exit_code, 0) << c.what;
    EXPECT_TRUE(r.out.empty()) << c.what << ": " << r.out;
    for (const auto& n : c.needles) EXPECT_TRUE(contains(r.err, n)) << c.what << ": " << n << " in " << r.err;
    EXPECT_TRUE(snapshot(good) == before) << c.what << ": the good directory changed (or got a "
                                             "leftover temporary file): "
                                          << ::testing::PrintToString(entries(good));
    EXPECT_EQ(slurp(plain_file), "not a directory\n") << c.what;
  }
  EXPECT_EQ(run("bake -q --atmosphere '" + bad_atmosphere.string() + "'" + into).exit_code, 2);
  EXPECT_EQ(run("bake -q --preset earth --out '" + good.string() + "' --size-scattering 8x15x8x4")
                .exit_code,
            2);
  const CmdResult c = check(good);
  EXPECT_EQ(c.exit_code, 0) << c.err;
}

// BUG (generator/src/bake_directory.cpp, bake_to_directory): a `--tables transmittance` bake
// into a directory whose scattering table was baked with another --samples writes the new
// transmittance.exr, then fails in write_manifest (base.scattering_samples is the option's
// default, 32, while the existing scattering files say 16): exit 2,
// and the directory no longer passes `check` (transmittance.exr no longer matches the old
// manifest). Expected: the manifest keeps the existing table's sample count and the bake
// succeeds; at the very least a failure must leave the directory as it was.
TEST_F(CliBake, PartialBakeIntoExistingDirectoryKeepsItConsistent) {
  REQUIRE_OPENCL();
  const fs::path out = bake("lut");  // scattering with --samples 16
  const std::string scattering = slurp(out / "scattering_rayleigh.exr") + slurp(out / "scattering_mie.exr");
  const auto before = snapshot(out);
  const CmdResult r = run("bake -q --preset earth --tables transmittance --size-transmittance 64x16 "
                          "--out '" + out.string() + "'");
  if (r.exit_code == 0) {
    EXPECT_TRUE(slurp(out / "scattering_rayleigh.exr") + slurp(out / "scattering_mie.exr") == scattering)
        << "the scattering files were not kept";
  } else {
    ADD_FAILURE() << "a transmittance-only bake into a directory of the same atmosphere should "
                     "succeed: " << r.err;
    EXPECT_TRUE(snapshot(out) == before) << "the failed bake changed the directory";
  }
  const CmdResult c = check(out);
  EXPECT_EQ(c.exit_code, 0) << "directory inconsistent after the bake: " << c.err;
}

// --- bake: option validation (no OpenCL needed: it all happens before the device) -----------

TEST_F(CliBake, RejectsBadOptionsWithExitCode2) {
  const fs::path out = dir_ / "never";
  struct Case {
    std::string option;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"--size-transmittance 64", {"--size-transmittance", "'64'", "MUxR"}},
      {"--size-transmittance 64xab", {"--size-transmittance", "ab", "MUxR"}},
      {"--size-transmittance 2x16", {"--size-transmittance", "2"}},
      {"--size-transmittance 63x16", {"--size-transmittance", "63", "even"}},
      {"--size-scattering 8x16x8", {"--size-scattering", "RxMUxMU_SxNU"}},
      {"--size-scattering 8x15x8x4", {"--size-scattering", "15", "even"}},
      {"--tables foo", {"--tables", "foo", "transmittance, scattering"}},
      {"--samples 12", {"--samples", "12", "multiple of 8"}},
      {"--samples -8", {"--samples", "-8"}},
      {"--transmittance-samples 12", {"--transmittance-samples", "12", "multiple of 8"}},
      {"--max-sun-zenith 80", {"--max-sun-zenith", "80", "90"}},
      {"--max-sun-zenith 180", {"--max-sun-zenith", "180"}},
  };
  for (const Case& c : cases) {
    const CmdResult r = run("bake --preset earth --out '" + out.string() + "' " + c.option);
    EXPECT_EQ(r.exit_code, 2) << c.option << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.option << ": " << r.out;
    for (const auto& n : c.needles) EXPECT_TRUE(contains(r.err, n)) << c.option << ": " << n << " in " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.option << " created the output directory";
  }
  const CmdResult none = run("bake --out '" + out.string() + "'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(contains(none.err, "--preset")) << none.err;
  const CmdResult no_out = run("bake --preset earth");
  EXPECT_NE(no_out.exit_code, 0);
  EXPECT_TRUE(contains(no_out.err, "--out")) << no_out.err;
}

// BUG (tools/cli/src/bake_command.cpp, parse_size): std::getline drops a trailing empty field, so
// "64x16x" parses as 64x16 and bakes; a malformed size must be rejected like "64".
TEST_F(CliBake, RejectsSizeWithTrailingSeparator) {
  const fs::path out = dir_ / "never";
  for (const char* option : {"--size-transmittance 64x16x --size-scattering 8x16x8x4",
                             "--size-transmittance 64x16 --size-scattering 8x16x8x4x"}) {
    const CmdResult r = run("bake -q --preset earth --out '" + out.string() + "' " + option +
                            " --samples 16 --transmittance-samples 32");
    EXPECT_EQ(r.exit_code, 2) << option << " accepted: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << option << " baked a directory";
    fs::remove_all(out);
  }
}

// BUG (tools/cli/src/bake_command.cpp, run_bake; tools/cli/include/skylut/cli/cli_commands.hpp BakeCommand):
// 0 is the "not given" sentinel of --samples, --transmittance-samples and --max-sun-zenith, so
// an explicit 0 silently bakes with the default (48, 128, 120 deg) instead of being rejected
// as out of range like 12 or 80 are.
TEST_F(CliBake, RejectsExplicitZeroInsteadOfUsingTheDefault) {
  const fs::path out = dir_ / "never";
  for (const char* option : {"--samples 0", "--transmittance-samples 0", "--max-sun-zenith 0"}) {
    const CmdResult r = run("bake -q --preset earth --out '" + out.string() + "' " +
                            "--size-transmittance 64x16 --size-scattering 8x16x8x4 " + option);
    EXPECT_EQ(r.exit_code, 2) << option << " accepted: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << option << " baked a directory";
    fs::remove_all(out);
  }
}

// --- check ------------------------------------------------------------------------------------

TEST_F(CliBake, CheckRejectsDamagedDirectories) {
  const CmdResult empty = check(dir_);  // no manifest at all: no OpenCL needed
  EXPECT_NE(empty.exit_code, 0);
  EXPECT_TRUE(contains(empty.err, "skylut.json")) << empty.err;
  const CmdResult missing = check(dir_ / "nope");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_TRUE(contains(missing.err, "nope")) << missing.err;

  REQUIRE_OPENCL();
  const fs::path good = bake("good");
  ASSERT_EQ(check(good).exit_code, 0);
  const auto copy = [&](const std::string& name) {
    const fs::path to = dir_ / name;
    fs::copy(good, to, fs::copy_options::recursive);
    return to;
  };

  const fs::path no_manifest = copy("no_manifest");
  fs::remove(no_manifest / "skylut.json");
  const CmdResult a = check(no_manifest);
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_TRUE(contains(a.err, "skylut.json")) << a.err;
  EXPECT_FALSE(contains(a.out, "valid")) << a.out;

  const fs::path truncated = copy("truncated");
  fs::resize_file(truncated / "scattering_mie.exr", fs::file_size(truncated / "scattering_mie.exr") / 2);
  const CmdResult b = check(truncated);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_TRUE(contains(b.err, "scattering_mie.exr")) << b.err;
  EXPECT_FALSE(contains(b.out, "valid")) << b.out;

  for (const char* table : {"transmittance.exr", "scattering_rayleigh.exr", "scattering_mie.exr"}) {
    const fs::path flipped = copy(std::string("flipped_") + table);
    std::string bytes = slurp(flipped / table);
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
    std::ofstream(flipped / table, std::ios::binary | std::ios::trunc) << bytes;
    ASSERT_EQ(fs::file_size(flipped / table), fs::file_size(good / table));
    const CmdResult c = check(flipped);
    EXPECT_EQ(c.exit_code, 2) << table;
    EXPECT_TRUE(contains(c.err, table)) << c.err;
    EXPECT_FALSE(contains(c.out, "valid")) << c.out;
  }
}

// --- eval --lut --------------------------------------------------------------------------------

// The rule of docs/cli.md: max over channels of |lut - ref| / ref; a zero reference counts 0
// if the table agrees and 1 otherwise.
double max_rel_error(const nlohmann::json& got, const nlohmann::json& want) {
  double e = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double g = got[c].get<double>(), w = want[c].get<double>();
    if (w != 0.0) e = std::max(e, std::abs(g - w) / std::abs(w));
    else if (g != 0.0) e = std::max(e, 1.0);
  }
  return e;
}

TEST_F(CliBake, EvalWithLutAddsTableSampledFields) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut");
  const CmdResult r = run("eval --lut '" + lut.string() + "'" + kGeometry);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = parse_single_line(r.out);
  for (const char* key : {"transmittance", "rayleigh", "mie", "radiance", "error_estimate",
                          "lut_transmittance", "lut_transmittance_rel_error", "lut_rayleigh",
                          "lut_mie", "lut_radiance", "lut_rel_error"})
    EXPECT_TRUE(j.contains(key)) << key << " in " << r.out;
  EXPECT_FALSE(j.contains("lut_note")) << "sun at 30 deg is inside the table";
  for (const char* key : {"lut_transmittance", "lut_rayleigh", "lut_mie", "lut_radiance"}) {
    ASSERT_TRUE(j[key].is_array() && j[key].size() == 3) << key;
    for (int c = 0; c < 3; ++c) EXPECT_GT(j[key][c].get<double>(), 0.0) << key << "[" << c << "]";
  }
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(j["lut_radiance"][c].get<double>(),
                j["lut_rayleigh"][c].get<double>() + j["lut_mie"][c].get<double>(),
                1e-12 * j["lut_radiance"][c].get<double>());

  const double expected = max_rel_error(j["lut_radiance"], j["radiance"]);
  const double got = j["lut_rel_error"].get<double>();
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(got, expected, 1e-12 * expected);
  const double expected_t = max_rel_error(j["lut_transmittance"], j["transmittance"]);
  EXPECT_NEAR(j["lut_transmittance_rel_error"].get<double>(), expected_t, 1e-12 * expected_t);
  // Small tables, but still a sky: within a few tens of percent of the reference.
  EXPECT_LT(got, 0.5);
  EXPECT_LT(j["lut_transmittance_rel_error"].get<double>(), 0.05);

  // The same atmosphere named explicitly: the same line.
  const CmdResult same = run("eval --preset earth --lut '" + lut.string() + "'" + kGeometry);
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_EQ(same.out, r.out);

  // A sun below the table's range is clamped and says so.
  const CmdResult night = run("eval --lut '" + lut.string() +
                              "' --altitude 0 --view-zenith 60 --sun-zenith 150 --azimuth 0");
  ASSERT_EQ(night.exit_code, 0) << night.err;
  const auto n = parse_single_line(night.out);
  EXPECT_TRUE(n.contains("lut_note")) << night.out;
  EXPECT_NEAR(n["lut_rel_error"].get<double>(), max_rel_error(n["lut_radiance"], n["radiance"]), 1e-12);
}

TEST_F(CliBake, EvalWithLutRejectsAnotherAtmosphere) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut");
  const CmdResult r = run("eval --preset seed --lut '" + lut.string() + "'" + kGeometry);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "another atmosphere")) << r.err;
  EXPECT_TRUE(contains(r.err, lut.string())) << r.err;

  const CmdResult missing = run("eval --lut '" + (dir_ / "nope").string() + "'" + kGeometry);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(missing.out.empty());
  EXPECT_TRUE(contains(missing.err, "nope")) << missing.err;
}

// --- accuracy -----------------------------------------------------------------------------------

TEST_F(CliBake, AccuracyJsonHasTheThreeStatistics) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut");
  const CmdResult r = run("accuracy --lut '" + lut.string() + "' --count 200 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["geometries"], 200);
  EXPECT_EQ(j["reference_tolerance"], 1e-8);
  EXPECT_LE(j["reference_max_error_estimate"].get<double>(), 1e-7);
  for (const char* name : {"transmittance", "radiance_sun_above_horizon",
                           "radiance_all_suns_floor_1e-4_noon"}) {
    ASSERT_TRUE(j.contains(name)) << name << " in " << r.out;
    const auto& s = j[name];
    for (const char* key : {"count", "median", "p99", "max", "max_at"})
      ASSERT_TRUE(s.contains(key)) << name << "." << key;
    for (const char* key : {"altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg"})
      EXPECT_TRUE(s["max_at"].contains(key)) << name << ".max_at." << key;
    EXPECT_GT(s["count"].get<int>(), 0) << name;
    EXPECT_LE(s["count"].get<int>(), 200) << name;
    const double median = s["median"].get<double>(), p99 = s["p99"].get<double>(),
                 max = s["max"].get<double>();
    EXPECT_GE(median, 0.0) << name;
    EXPECT_LE(median, p99) << name;
    EXPECT_LE(p99, max) << name;
  }
  EXPECT_EQ(j["transmittance"]["count"], 200);
  EXPECT_EQ(j["radiance_all_suns_floor_1e-4_noon"]["count"], 200);

  // Same numbers, deterministic, human-readable without --json.
  const CmdResult again = run("accuracy --lut '" + lut.string() + "' --count 200 --json -q");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_TRUE(again.err.empty()) << again.err;
  EXPECT_EQ(again.out, r.out);
  const CmdResult text = run("accuracy --lut '" + lut.string() + "' --count 200 --quiet");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "transmittance")) << text.out;
  EXPECT_TRUE(contains(text.out, "median")) << text.out;
}

TEST_F(CliBake, AccuracyOfTransmittanceOnlyDirectory) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut", " --tables transmittance");
  const CmdResult r = run("accuracy --lut '" + lut.string() + "' --count 50 --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.contains("transmittance"));
  EXPECT_FALSE(j.contains("radiance_sun_above_horizon"));
  EXPECT_FALSE(j.contains("radiance_all_suns_floor_1e-4_noon"));
}

// BUG (tools/cli/src/accuracy_command.cpp, run_accuracy: `const ReferenceIntegrator ref(...)`): an
// out-of-range --tolerance escapes as std::invalid_argument, so main prints
// "skylut: failed: tolerance = 1 ..." and exits 1 (the work failed) instead of 2 (invalid
// input) as `eval --tolerance 1` does.
TEST_F(CliBake, AccuracyRejectsBadToleranceAsInvalidInput) {
  REQUIRE_OPENCL();
  const fs::path lut = bake("lut");
  const CmdResult r = run("accuracy --lut '" + lut.string() + "' --count 10 -q --tolerance 1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "tolerance")) << r.err;
}

TEST_F(CliBake, AccuracyRejectsDamagedDirectory) {
  const CmdResult r = run("accuracy --lut '" + (dir_ / "nope").string() + "' --count 10");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(contains(r.err, "nope")) << r.err;
}

// --- devices, help ------------------------------------------------------------------------------

TEST_F(CliBake, DevicesListsIndexedDevices) {
  REQUIRE_OPENCL();
  const CmdResult r = run("devices");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.rfind("0: ", 0), 0u) << r.out;
  // Index 0 selects the first device; an unknown name is a failure naming the selector.
  EXPECT_EQ(run("bake -q --preset earth --device 0 --out '" + (dir_ / "d").string() + "'" + kSmall)
                .exit_code,
            0);
  const CmdResult bad = run("bake -q --preset earth --device no-such-device-xyz --out '" +
                            (dir_ / "e").string() + "'" + kSmall);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_TRUE(contains(bad.err, "no-such-device-xyz")) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "e"));
}

TEST_F(CliBake, HelpMentionsEveryFlag) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"bake",
       {"--preset", "--atmosphere", "--out", "--tables", "--size-transmittance",
        "--size-scattering", "--samples", "--transmittance-samples", "--max-sun-zenith", "--half",
        "--no-compression", "--device", "--json", "--quiet", "-q"}},
      {"info", {"path", "--json"}},
      {"check", {"dir"}},
      {"accuracy", {"--lut", "--count", "--tolerance", "--threads", "--json", "--quiet", "-q"}},
      {"devices", {"--help"}},
      {"eval", {"--lut", "--threads", "--quiet"}},
  };
  for (const auto& [cmd, flags] : commands) {
    const CmdResult r = run(cmd + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_TRUE(contains(r.out, "Usage")) << cmd;
    for (const auto& f : flags) EXPECT_TRUE(contains(r.out, f)) << cmd << " --help lacks " << f;
  }
  const CmdResult top = run("--help");
  for (const char* cmd : {"bake", "devices", "info", "check", "accuracy"})
    EXPECT_TRUE(contains(top.out, cmd)) << cmd;
}

}  // namespace

namespace {
// Without any OpenCL platform (the ICD loader pointed at an empty vendor directory, which works
// whether or not PoCL is installed) bake fails with a message saying what to install, exit 1,
// and leaves no output directory.
TEST_F(CliBake, NoOpenClPlatformIsAClearError) {
  const fs::path vendors = dir_ / "no_vendors";
  fs::create_directories(vendors);
  const fs::path out = dir_ / "sky";
  const CmdResult r = run_shell("OCL_ICD_VENDORS='" + vendors.string() + "' '" + SKYLUT_EXE +
                                "' bake --preset earth --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "no OpenCL platform")) << r.err;
  EXPECT_TRUE(contains(r.err, "pocl-opencl-icd")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(r.out.empty());
}
}  // namespace

namespace {
// An atmosphere the quadrature cannot resolve (coefficients x1000: extinction length ~30 m)
// still bakes, but says so on stderr, even with -q, and in --json; Earth does not.
TEST_F(CliBake, OpticallyThickAtmosphereWarns) {
  REQUIRE_OPENCL();
  std::string thick = run("preset earth").out;
  for (const char* v : {"5.802e-6", "13.558e-6", "33.1e-6", "3.996e-6", "4.440e-6"}) {
    const std::string from(v);
    const std::string to = std::to_string(std::stod(from) * 1000.0);
    for (auto at = thick.find(from); at != std::string::npos; at = thick.find(from, at + to.size()))
      thick.replace(at, from.size(), to);
  }
  const fs::path atm = write("thick.json", thick);
  const CmdResult r = run("bake -q --json --atmosphere '" + atm.string() + "' --out '" +
                          (dir_ / "thick").string() + "'" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "skylut: warning: optically thick atmosphere")) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["warnings"].empty());
  const CmdResult earth = run("bake -q --json --preset earth --out '" + (dir_ / "earth").string() + "'" + kSmall);
  ASSERT_EQ(earth.exit_code, 0) << earth.err;
  EXPECT_TRUE(nlohmann::json::parse(earth.out)["warnings"].empty());
  EXPECT_FALSE(contains(earth.err, "warning"));
}
// --- bake: scene profiles (docs/profiles.md) --------------------------------------------------

TEST_F(CliBake, ProfilesAreListedAndPrintedAsJson) {
  const CmdResult list = run("profiles");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  for (const char* name : {"ground", "flight", "space", "static-noon"}) EXPECT_TRUE(contains(list.out, name)) << name;
  const CmdResult ground = run("profile ground");
  ASSERT_EQ(ground.exit_code, 0) << ground.err;
  const auto j = nlohmann::json::parse(ground.out);
  EXPECT_EQ(j["altitude_m"], nlohmann::json::array({0.0, 2000.0}));
  const CmdResult bad = run("profile nope");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(contains(bad.err, "unknown profile \"nope\"")) << bad.err;
}

TEST_F(CliBake, ProfileFlagsBakeADomainThatEvalMarksOutside) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "fixed";
  const CmdResult r = run("bake -q --json --preset earth --altitude 0 --sun-zenith 40 --components rayleigh "
                          "--camera-inside --size-scattering 1x16x1x8 --size-transmittance 64x16 --out '" +
                          out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto timing = nlohmann::json::parse(r.out);
  EXPECT_EQ(timing["profile"]["sun_zenith_deg"], 40.0);
  ASSERT_EQ(check(out).exit_code, 0);
  const auto info = nlohmann::json::parse(run("info --json '" + (out / "scattering_rayleigh.exr").string() + "'").out);
  EXPECT_EQ(info["size_r"], 1);
  EXPECT_EQ(info["components"], "rayleigh");
  EXPECT_EQ(info["channels"], nlohmann::json::array({"R", "G", "B"}));
  EXPECT_FALSE(fs::exists(out / "scattering_mie.exr"));  // a component left out has no file
  // Inside the domain no note about it; outside (another altitude, another sun) a lut_note.
  const auto inside = nlohmann::json::parse(run("eval --lut '" + out.string() + "' --altitude 0 --view-zenith 60 "
                                                "--sun-zenith 40 --azimuth 10 -q").out);
  EXPECT_FALSE(contains(inside.value("lut_note", ""), "outside the table's domain")) << inside.dump();
  const auto outside = nlohmann::json::parse(run("eval --lut '" + out.string() + "' --altitude 3000 --view-zenith 60 "
                                                 "--sun-zenith 70 --azimuth 10 -q").out);
  const std::string note = outside.value("lut_note", "");
  EXPECT_TRUE(contains(note, "altitude outside the table's domain [0, 0] m: clamped")) << note;
  EXPECT_TRUE(contains(note, "sun zenith outside the table's domain [40, 40] deg: clamped")) << note;
}

TEST_F(CliBake, ContradictoryProfilesAreRejectedWithExit2AndNothingWritten) {
  const fs::path out = dir_ / "never";
  struct Case {
    std::string args, message;
  };
  const fs::path file = write("bad_profile.json", R"({"name":"mine","altitude_m":[0,5e5]})");
  for (const Case& c : std::vector<Case>{
           {"--profile ground --sun-zenith-range 0,110", "need lookups at the shadow's exit"},
           {"--altitude-range 3000,1000", "--altitude-range = '3000,1000': MIN > MAX"},
           {"--profile '" + file.string() + "'", "outside the atmosphere [0, 100000]"},
           {"--profile ground --size-scattering 1x80x36x13", "sizes.scattering_r: 1"},
           {"--components ozone", "unknown component 'ozone'"},
           {"--profile nosuch", "unknown profile"}}) {
    const CmdResult r = run("bake -q --preset earth " + c.args + " --out '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

// `info DIR` prints the atmosphere once: the manifest's; each table says its own agrees.
TEST_F(CliBake, InfoPrintsTheAtmosphereOnce) {
  REQUIRE_OPENCL();
  const fs::path out = bake("a");
  const CmdResult r = run("info '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t n = 0;
  for (std::size_t at = r.out.find("\"bottom_radius_m\""); at != std::string::npos;
       at = r.out.find("\"bottom_radius_m\"", at + 1))
    ++n;
  EXPECT_EQ(n, 1u) << r.out;  // was 3: the manifest's and each table's copy
  std::size_t agree = 0;
  for (std::size_t at = r.out.find("the directory's, above"); at != std::string::npos;
       at = r.out.find("the directory's, above", at + 1))
    ++agree;
  EXPECT_EQ(agree, 3u) << r.out;  // transmittance and the two scattering files
  // A single table still prints its own.
  const CmdResult table = run("info '" + (out / "scattering_rayleigh.exr").string() + "'");
  EXPECT_TRUE(contains(table.out, "\"bottom_radius_m\"")) << table.out;
}

// Progress into a log (not a terminal): at most one line per tenth of the bake. 32 altitude
// slices report 33 fractions; stderr holds at most 10 progress lines, the verification's line and
// the summary.
TEST_F(CliBake, ProgressIntoALogIsAtMostOneLinePerTenth) {
  REQUIRE_OPENCL();
  const CmdResult r = run("bake --preset earth --out '" + (dir_ / "a").string() +
                          "' --size-transmittance 64x16 --size-scattering 32x16x8x4 --samples 16 "
                          "--transmittance-samples 32");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.err);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  EXPECT_LE(lines.size(), 12u) << r.err;
  EXPECT_GE(lines.size(), 4u) << r.err;
  EXPECT_TRUE(contains(lines[lines.size() - 2], "bake: verified 2000 geometries")) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_TRUE(contains(lines.back(), "bake: wrote")) << r.err;
  EXPECT_TRUE(contains(r.err, "bake: scattering 100 %\n")) << r.err;  // the end is always reported
}

// On a terminal (a pseudo-terminal from script(1)): one line rewritten with carriage returns.
TEST_F(CliBake, ProgressOnATerminalIsOneSelfUpdatingLine) {
  REQUIRE_OPENCL();
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) not found (bsdutils)";
  const std::string bake = std::string("'") + SKYLUT_EXE + "' bake --preset earth --out '" + (dir_ / "a").string() +
                           "' --size-transmittance 64x16 --size-scattering 32x16x8x4 --samples 16 "
                           "--transmittance-samples 32 >/dev/null";
  // script runs the command on a pseudo-terminal and copies what it printed to stdout.
  const CmdResult r = run_shell("script -qec \"" + bake + "\" /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::size_t rewrites = 0;
  for (std::size_t at = r.out.find("\rbake: scattering"); at != std::string::npos;
       at = r.out.find("\rbake: scattering", at + 1))
    ++rewrites;
  EXPECT_EQ(rewrites, 32u) << r.out;  // every slice, on the same line
  std::size_t newlines = 0;
  for (char c : r.out) newlines += c == '\n' ? 1 : 0;
  EXPECT_EQ(newlines, 3u) << r.out;  // the progress line ended, the verification, the summary
}

}  // namespace

namespace skylut::test {
namespace {

// A schema 1 directory (scattering.exr, both components in one file) cannot keep its table
// beside a new one: a partial bake is refused before any work, naming the file and what to do;
// `check` refuses the directory with how to re-bake.
class CliBakeSchemaOne : public CliTest {};

TEST_F(CliBakeSchemaOne, PartialBakeAndCheckRefuseTheOldLayout) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  ASSERT_EQ(run("bake -q --preset earth --out '" + out.string() + "'" + kSmallBake).exit_code, 0);
  fs::copy_file(out / "scattering_rayleigh.exr", out / "scattering.exr");
  const auto before = snapshot(out);
  const CmdResult r = run("bake -q --preset earth --tables transmittance --out '" + out.string() + "'" + kSmallBake);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "scattering.exr")) << r.err;
  EXPECT_TRUE(contains(r.err, "schema 1")) << r.err;
  EXPECT_TRUE(contains(r.err, "--tables transmittance,scattering")) << r.err;
  EXPECT_TRUE(snapshot(out) == before);
  const CmdResult c = run("check '" + out.string() + "'");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_TRUE(contains(c.err, "re-bake")) << c.err;
}

}  // namespace
}  // namespace skylut::test
