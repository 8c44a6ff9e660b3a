// The sky-view path as users and scripts see it: `skylut render --method skyview` (the same sky
// as the per-pixel tables, its build and per-pixel times in the JSON), its rejected options, and
// `skylut bench --frames --quick` (frames.json: a list of rows with the contract's fields; no
// timing is asserted, only its consistency). Skips where Vulkan or OpenCL is missing.
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::CmdResult;
using skylut::test::contains;
using skylut::test::kSmallBake;
using skylut::test::slurp;

class CliSkyView : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("skylut_cli_skyview_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  CmdResult run(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const int rc = skylut::test::shell(std::string("'") + SKYLUT_EXE + "' " + args, out, err);
    return {rc, slurp(out), slurp(err)};
  }
  fs::path tables() {
    const fs::path d = dir_ / "tables";
    const CmdResult r = run("bake --preset earth -q --out '" + d.string() + "'" + kSmallBake);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d;
  }
  fs::path dir_;
};

bool missing_device(const CmdResult& r) {
  return r.exit_code == 1 && (contains(r.err, "no Vulkan device") || contains(r.err, "skylut: OpenCL: "));
}

// The sky-view image and the per-pixel tables' against the reference: the same statistics.
// The sky-view reproduces the tables' lookup to float32 rounding inside the atmosphere
// (tests/test_skyview_vulkan.cpp: max 4e-6 relative), so their p99 and max agree to 1e-4.
TEST_F(CliSkyView, RenderMatchesThePerPixelTables) {
  REQUIRE_OPENCL();
  const fs::path lut = tables();
  nlohmann::json j[2];
  const char* methods[2] = {"lut", "skyview"};
  for (int m = 0; m < 2; ++m) {
    const CmdResult r = run("render --lut '" + lut.string() + "' --out '" + (dir_ / methods[m]).string() +
                            ".exr' --width 64 --height 48 --projection perspective --camera-altitude 2 --view-zenith 85 --sun-zenith 80 "
                            "--compare --tolerance 1e-4 --json --method " + methods[m]);
    if (missing_device(r)) GTEST_SKIP() << r.err;
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j[m] = nlohmann::json::parse(r.out);
  }
  EXPECT_EQ(j[1]["method"], "skyview");
  // 8 x 16 x 8 x 4 tables at refinement 2: 2 (2 (4 - 1) + 1) = 14 wide, 2 (2 (16 / 2 - 1) + 1) = 30 high.
  EXPECT_EQ(j[1]["skyview_refinement"], 2);
  EXPECT_EQ(j[1]["skyview_width"], 14);
  EXPECT_EQ(j[1]["skyview_height"], 30);
  if (!j[1]["gpu_ms"].is_null()) {
    EXPECT_GT(j[1]["build_gpu_ms"].get<double>(), 0.0);
    EXPECT_GT(j[1]["gpu_ms"].get<double>(), 0.0);
  }
  EXPECT_EQ(j[0]["compare"]["count"], j[1]["compare"]["count"]);
  EXPECT_NEAR(j[1]["compare"]["p99"].get<double>(), j[0]["compare"]["p99"].get<double>(), 1e-4);
  EXPECT_NEAR(j[1]["compare"]["max"].get<double>(), j[0]["compare"]["max"].get<double>(), 1e-4);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "skyview.exr"));
}

TEST_F(CliSkyView, RenderRejectsOptionsOfOtherMethods) {
  const std::string base = "render --preset earth --out '" + (dir_ / "x.png").string() +
                           "' --width 8 --height 8 --projection perspective --camera-altitude 2 --sun-zenith 40 ";
  const struct {
    std::string args, expected;
  } cases[] = {
      {"--method skyview --steps 16x8", "--steps applies to --method raymarch only (given with --method skyview)"},
      {"--method skyview --filtering manual", "--filtering applies to --method lut only (given with --method skyview)"},
      {"--method skyview --skyview-refinement 0", "--skyview-refinement 0: must be in [1, 16]"},
      {"--method skyview --skyview-refinement 17", "--skyview-refinement 17: must be in [1, 16]"},
      {"--method lut --skyview-refinement 2", "--skyview-refinement applies to --method skyview only"},
      {"--method sky", "--method = 'sky'; allowed: lut, raymarch, skyview"},
  };
  for (const auto& k : cases) {
    const CmdResult r = run(base + k.args);
    EXPECT_EQ(r.exit_code, 2) << k.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, k.expected)) << "expected '" << k.expected << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  }
}

// frames.json: a list of rows, each with exactly the contract's fields (and the extra ones
// documented in docs/cli.md), the three methods for every view, consistent times and errors.
TEST_F(CliSkyView, FramesQuickWritesTheRows) {
  const fs::path out = dir_ / "frames";
  const CmdResult r = run("bench --frames --quick -q --tolerance 1e-4 --out '" + out.string() + "'");
  if (missing_device(r)) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(slurp(out / "frames.json"));
  ASSERT_TRUE(rows.is_array());
  const std::set<std::string> number_fields = {"frame_ms", "build_ms", "pixel_ms", "rel_err_median", "rel_err_p99",
                                               "rel_err_max"};
  std::set<std::string> methods, views;
  for (const auto& row : rows) {
    for (const char* key : {"method", "config", "view"}) ASSERT_TRUE(row[key].is_string()) << key << row;
    for (const char* key : {"width", "height"}) ASSERT_TRUE(row[key].is_number_integer()) << key << row;
    for (const auto& key : number_fields) {
      ASSERT_TRUE(row[key].is_number()) << key << row;
      EXPECT_TRUE(std::isfinite(row[key].get<double>())) << key << row;
      EXPECT_GE(row[key].get<double>(), 0.0) << key << row;
    }
    const std::string method = row["method"];
    methods.insert(method);
    views.insert(row["view"].get<std::string>());
    EXPECT_EQ(row["width"], 320);
    EXPECT_EQ(row["height"], 180);
    EXPECT_DOUBLE_EQ(row["frame_ms"].get<double>(), row["build_ms"].get<double>() + row["pixel_ms"].get<double>());
    if (method == "skyview") EXPECT_GT(row["build_ms"].get<double>(), 0.0) << row;
    else EXPECT_EQ(row["build_ms"].get<double>(), 0.0) << row;
    if (method == "raymarch") EXPECT_EQ(row["config"], "16x8");
    EXPECT_LE(row["rel_err_median"].get<double>(), row["rel_err_p99"].get<double>());
    EXPECT_LE(row["rel_err_p99"].get<double>(), row["rel_err_max"].get<double>());
    EXPECT_GT(row["error_pixels"].get<int>(), 0);
  }
  EXPECT_EQ(methods, (std::set<std::string>{"skyview", "lut", "raymarch"}));
  EXPECT_EQ(views, (std::set<std::string>{"noon", "space"}));
  EXPECT_EQ(rows.size(), 3 * views.size());
  const nlohmann::json run_info = nlohmann::json::parse(slurp(out / "frames_run.json"));
  EXPECT_EQ(run_info["quick"], true);
  EXPECT_EQ(run_info["targets"].size(), views.size());
  // The multiple component's cost: the sky-view and per-pixel paths per view on tables with it,
  // beside the same path's frame on the default tables (a row of frames.json).
  ASSERT_EQ(run_info["multiple_scattering"].size(), 2 * views.size());
  for (const auto& m : run_info["multiple_scattering"]) {
    const std::string method = m["method"];
    EXPECT_TRUE(method == "skyview" || method == "lut") << m;
    EXPECT_GT(m["frame_ms"].get<double>(), 0.0) << m;
    EXPECT_DOUBLE_EQ(m["frame_ratio"].get<double>(), m["frame_ms"].get<double>() / m["single_frame_ms"].get<double>());
    bool paired = false;
    for (const auto& row : rows)
      paired |= row["method"] == m["method"] && row["view"] == m["view"] && row["config"] == m["config"] &&
                row["frame_ms"] == m["single_frame_ms"];
    EXPECT_TRUE(paired) << m;
  }
  const std::string md = slurp(out / "frames.md");
  EXPECT_TRUE(contains(md, "| 320x180 | noon | skyview |"));
  EXPECT_TRUE(contains(md, "With the multiple component")) << md;
}

TEST_F(CliSkyView, FramesRejectsTheSweepsOptions) {
  const std::string o = " --out '" + (dir_ / "o").string() + "'";
  for (const std::string args : {o + " --configs default", o + " --profiles", o + " --docs x.md"}) {
    const CmdResult r = run("bench --frames -q" + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "--frames takes")) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "o"));
  }
  const CmdResult help = run("bench --help");
  EXPECT_TRUE(contains(help.out, "--frames")) << help.out;
}

}  // namespace
