// `skylut render` as users and scripts see it: the PNG/EXR files (size, channels, metadata),
// what the pictures must show (a blue noon zenith, black fisheye corners, a red sunset
// horizon, black space), tables and ray-march agreeing within the ray-march's measured error,
// --compare's images and numbers, and every rejected option as message + exit code with
// nothing written. Images are tiny (64 x 48) and the tables small, so the suite stays fast.
// Tests that render skip where `skylut render` reports no Vulkan device (or, for tables, where
// `skylut devices` finds no OpenCL device).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <OpenImageIO/imageio.h>

#include "cli_harness.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::kSmallBake;
using skylut::test::opencl_available;
using skylut::test::CmdResult;
using skylut::test::slurp;

using skylut::test::contains;

std::string exe() { return std::string("'") + SKYLUT_EXE + "'"; }

// A shared scratch directory for the whole suite: the small baked tables and the probes.
const fs::path& suite_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("skylut_render_suite_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

CmdResult run_in_suite(const std::string& args) {
  const fs::path out = suite_dir() / "probe.stdout", err = suite_dir() / "probe.stderr";
  const int rc = skylut::test::shell(exe() + " " + args, out, err);
  return {rc, slurp(out), slurp(err)};
}

// Small earth tables (the sizes of test_cli_bake.cpp), baked once for the suite.
const fs::path& small_tables() {
  static const fs::path dir = [] {
    const fs::path d = suite_dir() / "small";
    const CmdResult r = run_in_suite("bake --preset earth -q --out '" + d.string() +
                                     "'" + kSmallBake);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d;
  }();
  return dir;
}

class SuiteCleanup : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(suite_dir()); }
};
const auto* const g_cleanup = ::testing::AddGlobalTestEnvironment(new SuiteCleanup);

// Runs `skylut render` (CliRender::render) and skips the test where it reports no Vulkan
// device; any other failure fails the test. The result is in last_.
#define RENDER(name, args)                                                                     \
  do {                                                                                         \
    last_ = render(name, args);                                                                \
    if (last_.exit_code == 1 && contains(last_.err, "no Vulkan device"))                       \
      GTEST_SKIP() << "skylut render reports no Vulkan device: " << last_.err;                 \
    ASSERT_EQ(last_.exit_code, 0) << last_.err;                                                \
  } while (0)

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> channel_names;
  OIIO::TypeDesc format;
  OIIO::ImageSpec spec;
  std::vector<float> pixels;
  const float* at(int x, int y) const {
    return &pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                   static_cast<std::size_t>(channels)];
  }
};

Image read_image(const fs::path& path) {
  Image img;
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    ADD_FAILURE() << "cannot open " << path << ": " << OIIO::geterror();
    return img;
  }
  img.spec = in->spec();
  img.width = img.spec.width;
  img.height = img.spec.height;
  img.channels = img.spec.nchannels;
  img.channel_names = img.spec.channelnames;
  img.format = img.spec.format;
  img.pixels.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) *
                    static_cast<std::size_t>(img.channels));
  EXPECT_TRUE(in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::FLOAT, img.pixels.data())) << in->geterror();
  in->close();
  return img;
}

// The files of a directory other than the harness's stdout/stderr.
std::set<std::string> outputs(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n != "stdout" && n != "stderr") names.insert(n);
  }
  return names;
}

const std::string kSmall = " --width 64 --height 48";
const std::string kNoonView = " --projection perspective --camera-altitude 0 --view-zenith 70 --sun-zenith 40";

class CliRender : public skylut::test::CliTest {
 protected:
  // `skylut render ARGS --out dir_/NAME -q` (use RENDER, which checks the result).
  CmdResult render(const std::string& name, const std::string& args) {
    return run("render -q --out '" + (dir_ / name).string() + "'" + args);
  }
  CmdResult last_;
  std::string small_lut() { return " --lut '" + small_tables().string() + "'"; }
};

TEST_F(CliRender, HelpListsEveryOption) {
  const CmdResult r = run("render --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* option :
       {"--lut", "--preset", "--atmosphere", "--out", "--width", "--height", "--projection", "--camera-altitude",
        "--view-zenith", "--view-azimuth", "--fov", "--sun-zenith", "--sun-azimuth", "--method", "--filtering",
        "--steps", "--exposure", "--channel", "--no-sun-disc", "--ground-albedo", "--compare", "--tolerance", "--threads", "--repeat",
        "--json", "--quiet"})
    EXPECT_TRUE(contains(r.out, option)) << option;
}

// --ground-albedo: sky pixels are unchanged; a ground pixel gains albedo / pi x (sun + sky)
// through its transmittance, linear in the albedo; at the nadir of a camera 2 m up (transmittance
// 1 - 2e-5, the point's sun cosine that of the camera to 3e-7) that is albedo / pi times the
// `skylut irradiance --lut` surface irradiance facing up, but for the sky part's interpolation
// from 48 sun cosines (step 0.025) and the float image: measured 3.7e-5 relative (printed),
// bound 1e-3.
TEST_F(CliRender, GroundAlbedoLightsTheGroundWithSunAndSky) {
  REQUIRE_OPENCL();
  const std::string view = small_lut() + " --width 33 --height 33 --projection perspective --camera-altitude 2"
                           " --view-zenith 180 --fov 150 --sun-zenith 40 --no-sun-disc";
  RENDER("plain.exr", view);
  RENDER("lit.exr", view + " --ground-albedo 0.2,0.2,0.2");
  RENDER("half.exr", view + " --ground-albedo 0.1,0.1,0.1");
  const Image plain = read_image(dir_ / "plain.exr"), lit = read_image(dir_ / "lit.exr"),
              half = read_image(dir_ / "half.exr");
  const CmdResult irr = run("irradiance -q --lut '" + small_tables().string() + "' --sun-zenith 40");
  ASSERT_EQ(irr.exit_code, 0) << irr.err;
  const auto j = nlohmann::json::parse(irr.out);
  for (int c = 0; c < 3; ++c) {
    const double want = 0.2 / std::numbers::pi * j["lut_surface_irradiance"][c].get<double>();
    const double got = lit.at(16, 16)[c] - plain.at(16, 16)[c];
    EXPECT_NEAR(got, want, 1e-3 * want) << "channel " << c;
    std::printf("ground at the nadir, channel %d: %.3e relative\n", c, std::abs(got - want) / want);
  }
  std::size_t ground = 0;
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 33; ++x)
      for (int c = 0; c < 3; ++c) {
        const double added = lit.at(x, y)[c] - plain.at(x, y)[c], added_half = half.at(x, y)[c] - plain.at(x, y)[c];
        EXPECT_GE(added, 0.0);
        // Linear in the albedo, to float rounding of the pixel (1e-6 relative of the lit value).
        EXPECT_NEAR(added, 2.0 * added_half, 1e-6 * lit.at(x, y)[c] + 1e-12);
        if (c == 0 && added > 0.0) ++ground;
      }
  EXPECT_GT(ground, 600u);  // a 150 deg view straight down: most of the 1089 pixels are ground
  const CmdResult bad = run("render -q --out '" + (dir_ / "x.png").string() + "'" + view + " --ground-albedo 2,0,0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(contains(bad.err, "--ground-albedo = '2,0,0'")) << bad.err;
}

// PNG: 8-bit sRGB RGB at the asked size; EXR: float RGBA with the camera in its header; no
// temporary is left behind.
TEST_F(CliRender, WritesPngAndExrOfTheAskedSize) {
  REQUIRE_OPENCL();
  RENDER("sky.png", small_lut() + kSmall + kNoonView);
  RENDER("sky.exr", small_lut() + kSmall + kNoonView + " --view-azimuth 30 --fov 75");
  EXPECT_EQ(outputs(dir_), (std::set<std::string>{"sky.exr", "sky.png"}));

  const Image png = read_image(dir_ / "sky.png");
  EXPECT_EQ(png.width, 64);
  EXPECT_EQ(png.height, 48);
  EXPECT_EQ(png.channels, 3);
  EXPECT_EQ(png.format, OIIO::TypeDesc::UINT8);

  const Image exr = read_image(dir_ / "sky.exr");
  EXPECT_EQ(exr.width, 64);
  EXPECT_EQ(exr.height, 48);
  EXPECT_EQ(exr.channel_names, (std::vector<std::string>{"R", "G", "B", "A"}));
  EXPECT_EQ(exr.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(exr.spec.get_string_attribute("skylut:method"), "lut");
  EXPECT_EQ(exr.spec.get_string_attribute("skylut:projection"), "perspective");
  EXPECT_EQ(exr.spec.get_string_attribute("skylut:atmosphere"), "earth");
  EXPECT_DOUBLE_EQ(exr.spec.get_float_attribute("skylut:view_zenith_deg"), 70.0);
  EXPECT_DOUBLE_EQ(exr.spec.get_float_attribute("skylut:view_azimuth_deg"), 30.0);
  EXPECT_DOUBLE_EQ(exr.spec.get_float_attribute("skylut:fov_deg"), 75.0);
  EXPECT_DOUBLE_EQ(exr.spec.get_float_attribute("skylut:sun_zenith_deg"), 40.0);
  for (float v : exr.pixels) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
  }
  for (int y = 0; y < exr.height; ++y)
    for (int x = 0; x < exr.width; ++x) ASSERT_EQ(exr.at(x, y)[3], 1.0f);  // a perspective has no holes
}

// The all-sky fisheye from the ground at noon: the zenith (image centre) is blue, B > G > R;
// the corners lie outside the image circle: black, alpha 0.
TEST_F(CliRender, FisheyeNoonZenithIsBlueAndCornersAreBlack) {
  REQUIRE_OPENCL();
  RENDER("allsky.exr", small_lut() + kSmall + " --projection fisheye --camera-altitude 0 --sun-zenith 30");
  const Image img = read_image(dir_ / "allsky.exr");
  ASSERT_EQ(img.channels, 4);
  const float* zenith = img.at(32, 24);  // ~1.8 deg from the zenith
  EXPECT_GT(zenith[2], zenith[1]);
  EXPECT_GT(zenith[1], zenith[0]);
  EXPECT_GT(zenith[0], 0.0f);
  EXPECT_EQ(zenith[3], 1.0f);
  for (auto [x, y] : {std::pair{0, 0}, std::pair{63, 0}, std::pair{0, 47}, std::pair{63, 47}, std::pair{4, 24}})
    for (int c = 0; c < 4; ++c) EXPECT_EQ(img.at(x, y)[c], 0.0f) << x << "," << y << " channel " << c;
}

// Looking at the horizon towards the sun: 1.5 deg above the horizon the sunset sky (sun 2 deg
// up) is red-orange, R > G > B, and far redder than the noon sky there.
TEST_F(CliRender, SunsetIsRedderNearTheHorizonThanNoon) {
  REQUIRE_OPENCL();
  const std::string view = small_lut() + kSmall + " --projection perspective --camera-altitude 0 --view-zenith 85 --no-sun-disc";
  RENDER("noon.exr", view + " --sun-zenith 30");
  RENDER("sunset.exr", view + " --sun-zenith 88");
  const Image noon = read_image(dir_ / "noon.exr"), sunset = read_image(dir_ / "sunset.exr");
  const float* n = noon.at(32, 23);
  const float* s = sunset.at(32, 23);
  ASSERT_GT(n[2], 0.0f);
  ASSERT_GT(s[2], 0.0f);
  EXPECT_GT(s[0], s[1]);
  EXPECT_GT(s[1], s[2]);
  EXPECT_LT(n[0], n[2]);                        // noon: bluish even near the horizon
  EXPECT_GT(s[0] / s[2], 4.0f * (n[0] / n[2]));  // measured: 8.1 vs 0.46
  // Below the horizon the camera at 0 m sees the ground through no air: black.
  EXPECT_EQ(sunset.at(32, 30)[0], 0.0f);
}

// The tables and the ray-march render the same view; their difference is the ray-march's
// error, which --compare measures: every pixel's difference stays within the two renders'
// measured maximum errors, and the median difference is the ray-march's median error.
TEST_F(CliRender, LutAndRaymarchAgreeWithinTheMeasuredRaymarchError) {
  REQUIRE_OPENCL();
  const std::string view = kSmall + kNoonView + " --no-sun-disc --compare --json";
  RENDER("lut.exr", small_lut() + view);
  const auto lut = nlohmann::json::parse(last_.out);
  RENDER("rm.exr", small_lut() + " --method raymarch" + view);
  const auto rm = nlohmann::json::parse(last_.out);
  EXPECT_EQ(rm["view_steps"], 16);
  EXPECT_EQ(rm["light_steps"], 8);
  const double lut_max = lut["compare"]["max"], rm_max = rm["compare"]["max"], rm_median = rm["compare"]["median"];
  const std::vector<double> floor = lut["compare"]["floor"];
  const Image a = read_image(dir_ / "lut.exr"), b = read_image(dir_ / "rm.exr");
  std::vector<double> diff;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      double d = 0.0;
      for (int c = 0; c < 3; ++c)
        d = std::max(d, std::abs(a.at(x, y)[c] - b.at(x, y)[c]) / std::max<double>(a.at(x, y)[c], floor[c]));
      diff.push_back(d);
    }
  std::sort(diff.begin(), diff.end());
  std::printf("lut max error %.3g; raymarch 16x8 median %.3g max %.3g; lut - raymarch median %.3g max %.3g\n",
              lut_max, rm_median, rm_max, diff[diff.size() / 2], diff.back());
  // |rm - lut| / lut <= (|rm - ref| + |lut - ref|) / lut, and lut is within lut_max of ref.
  EXPECT_LE(diff.back(), (rm_max + lut_max) / (1.0 - lut_max) * 1.001);
  EXPECT_NEAR(diff[diff.size() / 2], rm_median, 0.5 * rm_median + lut_max);
  EXPECT_GT(rm_median, 10 * lut["compare"]["median"].get<double>());  // Smutny 2021's 16 x 8 is the coarse one
}

// --compare: both error images, and finite, small statistics; the tables are baked in memory
// from --preset (bake_s reported). The error EXR holds exactly the errors the JSON summarises.
TEST_F(CliRender, CompareWritesErrorImagesAndSmallStatistics) {
  REQUIRE_OPENCL();
  RENDER("noon.png", " --preset earth --compare --json" + kSmall + kNoonView);
  const CmdResult r = last_;
  EXPECT_EQ(outputs(dir_), (std::set<std::string>{"noon.png", "noon_error.exr", "noon_error.png"}));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["device"].get<std::string>().empty());
  EXPECT_EQ(j["method"], "lut");
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["height"], 48);
  EXPECT_EQ(j["pixels"], 64 * 48);
  EXPECT_EQ(j["out"], (dir_ / "noon.png").string());
  EXPECT_EQ(j["error_png"], (dir_ / "noon_error.png").string());
  EXPECT_EQ(j["error_exr"], (dir_ / "noon_error.exr").string());
  EXPECT_GT(j["bake_s"].get<double>(), 0.0);
  if (!j["gpu_ms"].is_null()) {
    EXPECT_GT(j["gpu_ms"].get<double>(), 0.0);
    EXPECT_NEAR(j["ns_per_pixel"].get<double>(), j["gpu_ms"].get<double>() * 1e6 / (64 * 48), 1e-6);
  }
  const auto& c = j["compare"];
  EXPECT_EQ(c["count"], 64 * 48);
  for (const char* k : {"median", "p99", "max", "reference_max_error_estimate"})
    ASSERT_TRUE(c[k].is_number() && std::isfinite(c[k].get<double>())) << k;
  const double median = c["median"], p99 = c["p99"], max = c["max"];
  EXPECT_LT(median, 0.01);
  EXPECT_LT(max, 0.05);  // default tables, sun up: docs/accuracy.md
  EXPECT_LE(median, p99);
  EXPECT_LE(p99, max);
  for (const char* k : {"x_px", "y_px", "altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg"})
    EXPECT_TRUE(c["max_at"][k].is_number()) << k;
  EXPECT_EQ(c["max_at"]["sun_zenith_deg"], 40.0);

  const Image png = read_image(dir_ / "noon_error.png");
  EXPECT_EQ(png.width, 64);
  EXPECT_EQ(png.height, 48 + 32);  // the colour bar below
  EXPECT_EQ(png.channels, 3);
  const Image exr = read_image(dir_ / "noon_error.exr");
  ASSERT_EQ(exr.channel_names, (std::vector<std::string>{"Y", "A"}));
  float exr_max = 0.0f;
  for (int y = 0; y < exr.height; ++y)
    for (int x = 0; x < exr.width; ++x) {
      EXPECT_EQ(exr.at(x, y)[1], 1.0f);
      exr_max = std::max(exr_max, exr.at(x, y)[0]);
    }
  EXPECT_FLOAT_EQ(exr_max, static_cast<float>(max));
  const int mx = c["max_at"]["x_px"], my = c["max_at"]["y_px"];
  EXPECT_FLOAT_EQ(exr.at(mx, my)[0], static_cast<float>(max));
}

TEST_F(CliRender, ChannelKeepsOneChannel) {
  RENDER("green.exr", " --preset earth --method raymarch --channel g" + kSmall + kNoonView);
  const Image img = read_image(dir_ / "green.exr");
  EXPECT_EQ(img.spec.get_string_attribute("skylut:channel"), "g");
  for (int y = 0; y < 20; ++y)  // the sky rows
    for (int x = 0; x < img.width; ++x) {
      ASSERT_EQ(img.at(x, y)[0], 0.0f);
      ASSERT_EQ(img.at(x, y)[2], 0.0f);
      ASSERT_GT(img.at(x, y)[1], 0.0f);
    }
}

// From 400 km (above the 100 km atmosphere), a fisheye of 360 deg centred on the nadir: the
// air below is sunlit in every channel; every ray at least 90 deg from the nadir (radius >= 8
// of the 16 px circle) looks away from the planet and misses the atmosphere (which ends 73 deg
// from the nadir): black.
TEST_F(CliRender, CameraInSpaceSeesLitAirBelowAndBlackSpace) {
  REQUIRE_OPENCL();
  RENDER("space.exr", small_lut() + " --width 32 --height 32 --projection fisheye --fov 360 --camera-altitude "
                                    "400000 --view-zenith 180 --sun-zenith 30");
  const Image img = read_image(dir_ / "space.exr");
  for (int c = 0; c < 3; ++c) EXPECT_GT(img.at(16, 16)[c], 0.0f) << c;
  int black = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const double r = std::hypot(x + 0.5 - 16, y + 0.5 - 16);
      if (r < 8 || r > 16) continue;
      ++black;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(img.at(x, y)[c], 0.0f) << x << "," << y;
      ASSERT_EQ(img.at(x, y)[3], 1.0f);  // inside the circle: a ray, just black
    }
  EXPECT_GT(black, 500);
}

// Every rejected value: exit 2, the option named, nothing written. Validation runs before the
// device is opened, so these need no Vulkan.
TEST_F(CliRender, BadInputExits2NamingTheOptionAndWritesNothing) {
  const std::string sky = " --preset earth";
  const std::string base = sky + " --camera-altitude 0 --sun-zenith 30";
  const std::string persp = base + " --projection perspective --width 64 --height 48";
  const std::string fish = base + " --projection fisheye --width 64 --height 48";
  const std::string out = " --out '" + (dir_ / "x.png").string() + "'";
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {base + " --projection perspective --width 0 --height 48" + out, "--width 0: must be in [1, 8192]"},
      {base + " --projection perspective --width 64 --height -3" + out, "--height -3: must be in [1, 8192]"},
      {base + " --projection perspective --width 8193 --height 48" + out, "--width 8193: must be in [1, 8192]"},
      {persp + " --fov 180" + out, "--fov 180: must be in (0, 180)"},
      {persp + " --fov 0" + out, "--fov 0: must be in (0, 180)"},
      {fish + " --fov 361" + out, "--fov 361: must be in (0, 360]"},
      {persp + " --view-zenith 181" + out, "--view-zenith 181: must be in [0, 180]"},
      {persp + " --view-zenith -1" + out, "--view-zenith -1: must be in [0, 180]"},
      {persp + " --view-azimuth 400" + out, "--view-azimuth 400: must be in [-360, 360]"},
      {sky + " --camera-altitude 0 --sun-zenith 190 --projection perspective --width 64 --height 48" + out,
       "--sun-zenith 190: must be in [0, 180]"},
      {sky + " --camera-altitude -5 --sun-zenith 30 --projection perspective --width 64 --height 48" + out,
       "--camera-altitude -5: must be in [0, 1000000000]"},
      {persp + " --out '" + (dir_ / "x.jpg").string() + "'", "--out"},
      {persp + " --out '" + (dir_ / "noext").string() + "'", "--out"},
      {persp + " --out '" + (dir_ / "missing" / "x.png").string() + "'", "does not exist"},
      {persp + " --method path" + out, "--method = 'path'"},
      {base + " --projection cube --width 64 --height 48" + out, "--projection = 'cube'"},
      {persp + " --method raymarch --steps 0x8" + out, "--steps 0x8: VIEW 0 must be in [1, 4096]"},
      {persp + " --method raymarch --steps 16" + out, "--steps = '16'"},
      {persp + " --steps 16x8" + out, "--steps applies to --method raymarch"},
      {persp + " --method raymarch --filtering manual" + out, "--filtering applies to --method lut"},
      {persp + " --filtering bilinear" + out, "--filtering = 'bilinear'"},
      {persp + " --channel y" + out, "--channel = 'y'"},
      {persp + " --exposure 100" + out, "--exposure 100: must be in [-64, 64]"},
      {persp + " --repeat 0" + out, "--repeat 0: must be in [1, 1000]"},
      {persp + " --compare --tolerance 1" + out, "--tolerance 1: must be in [1e-12, 0.1]"},
      {" --camera-altitude 0 --sun-zenith 30 --projection perspective --width 64 --height 48" + out, "no sky given"},
      {" --lut '" + (dir_ / "nowhere").string() + "' --camera-altitude 0 --sun-zenith 30 --projection perspective "
       "--width 64 --height 48" + out, "nowhere"},
  };
  for (const Case& k : cases) {
    const CmdResult r = run("render -q" + k.args);
    EXPECT_EQ(r.exit_code, 2) << k.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "skylut: error: ")) << r.err;
    EXPECT_TRUE(contains(r.err, k.expected)) << "expected '" << k.expected << "' in: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(outputs(dir_).empty()) << k.args;
  }
  const CmdResult venus = run("render -q --preset venus --camera-altitude 0 --sun-zenith 30 --projection perspective "
                              "--width 64 --height 48" + out);
  EXPECT_EQ(venus.exit_code, 2) << venus.err;
  EXPECT_TRUE(contains(venus.err, "venus")) << venus.err;
  EXPECT_TRUE(outputs(dir_).empty());
}

// A render that fails leaves an existing image (and error images) byte-identical, with no
// temporary beside them; one that succeeds replaces them.
TEST_F(CliRender, ExistingOutputIsNotReplacedOnFailure) {
  const fs::path png = write("sky.png", "old image"), err_png = write("sky_error.png", "old error map");
  const std::string view = " --camera-altitude 0 --sun-zenith 30 --projection perspective" + kSmall +
                           " --compare --out '" + png.string() + "'";
  // A bad option, a directory that is not a baked directory, a corrupted table.
  fs::create_directories(dir_ / "notlut");
  const std::vector<std::string> failing = {
      " --preset earth --fov 200" + view,
      " --lut '" + (dir_ / "notlut").string() + "'" + view,
  };
  for (const std::string& args : failing) {
    const CmdResult r = run("render -q" + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(slurp(png), "old image");
    EXPECT_EQ(slurp(err_png), "old error map");
    EXPECT_EQ(outputs(dir_), (std::set<std::string>{"notlut", "sky.png", "sky_error.png"}));
  }
  if (opencl_available()) {
    const fs::path broken = dir_ / "broken";
    fs::copy(small_tables(), broken);
    {
      std::string bytes = slurp(broken / "scattering_mie.exr");
      bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
      std::ofstream(broken / "scattering_mie.exr", std::ios::binary) << bytes;
    }
    const CmdResult r = run("render -q --lut '" + broken.string() + "'" + view);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "scattering_mie.exr")) << r.err;
    EXPECT_EQ(slurp(png), "old image");
    EXPECT_EQ(slurp(err_png), "old error map");
    EXPECT_EQ(outputs(dir_), (std::set<std::string>{"broken", "notlut", "sky.png", "sky_error.png"}));
  }
  if (opencl_available()) {
    const CmdResult r = run("render -q" + small_lut() + view);
    if (r.exit_code == 1 && contains(r.err, "no Vulkan device")) GTEST_SKIP() << "the successful render: " << r.err;
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_image(png).width, 64);
    EXPECT_EQ(read_image(err_png).height, 48 + 32);
  }
}

// Outside a scene profile's domain the tables clamp: render says so on stderr, one line per
// parameter (even with -q), as `eval --lut` does in lut_note; inside it, nothing. The warning
// comes before the Vulkan device is opened, so a missing device changes only the exit code.
TEST_F(CliRender, WarnsWhenTheCameraOrTheSunLeavesTheTablesDomain) {
  REQUIRE_OPENCL();
  const fs::path lut = dir_ / "ground";
  const CmdResult baked = run("bake -q --preset earth --profile ground --out '" + lut.string() +
                              "' --size-transmittance 64x16 --size-scattering 8x16x8x4 --samples 16 "
                              "--transmittance-samples 32");
  ASSERT_EQ(baked.exit_code, 0) << baked.err;
  const std::string view = " --lut '" + lut.string() + "' --projection fisheye --width 8 --height 8";
  auto warnings = [](const std::string& err) {
    std::vector<std::string> w;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);)
      if (contains(l, "warning:")) w.push_back(l);
    return w;
  };
  const CmdResult outside = render("out.png", view + " --camera-altitude 3000 --sun-zenith 100");
  if (outside.exit_code != 0) {
    EXPECT_TRUE(contains(outside.err, "no Vulkan device")) << outside.err;
  }
  const auto w = warnings(outside.err);
  ASSERT_EQ(w.size(), 2u) << outside.err;
  EXPECT_EQ(w[0], "skylut: warning: --camera-altitude 3000 lies outside the scattering table's domain [0, 2000] m: "
                  "the tables clamp the altitude there");
  EXPECT_EQ(w[1], "skylut: warning: --sun-zenith 100 lies outside the scattering table's domain [0, 90] deg: "
                  "the tables clamp the sun there");
  const CmdResult inside = render("in.png", view + " --camera-altitude 100 --sun-zenith 40");
  if (inside.exit_code != 0) {
    EXPECT_TRUE(contains(inside.err, "no Vulkan device")) << inside.err;
  }
  EXPECT_TRUE(warnings(inside.err).empty()) << inside.err;
  // The ray-march reads no table: nothing to warn about.
  const CmdResult raymarch = render("rm.png", view + " --method raymarch --steps 4x2 --camera-altitude 3000 --sun-zenith 100");
  EXPECT_TRUE(warnings(raymarch.err).empty()) << raymarch.err;
}

}  // namespace
