// `skylut view` as users run it, headless: the skylut executable under a private Xvfb (Mesa's
// llvmpipe OpenGL), driven by --frames/--script/--screenshot, its PNGs read back with
// OpenImageIO. Tests that need a display skip, with a message, where Xvfb is missing or does
// not start; the table bakes are small (sizes below) so the suite stays fast.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace fs = std::filesystem;

namespace {

// Small tables: the earth sky's colours survive them (a 16-texel altitude axis is coarse but
// the camera is at 2 m), and a bake takes ~0.1 s instead of 2.5 s.
const std::string kSmall =
    " --size-transmittance 128x32 --size-scattering 16x32x16x8 --no-ui --width 128 --height 72";

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A private X server on a free display (-displayfd: Xvfb picks it and reports it).
class Xvfb {
 public:
  Xvfb() {
    int fds[2];
    if (pipe(fds) != 0) {
      why_ = "pipe() failed";
      return;
    }
    pid_ = fork();
    if (pid_ == 0) {
      close(fds[0]);
      const int devnull = open("/dev/null", O_WRONLY);
      if (devnull >= 0) {
        dup2(devnull, 1);
        dup2(devnull, 2);
      }
      const std::string fd = std::to_string(fds[1]);
      execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x1024x24", "-nolisten", "tcp",
             "-noreset", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    if (pid_ < 0) {
      why_ = "fork() failed";
      close(fds[0]);
      return;
    }
    // Xvfb writes the display number once it accepts connections (10 s: it takes ~0.3 s).
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    while (poll(&p, 1, 10000) > 0) {
      char c;
      if (read(fds[0], &c, 1) != 1) break;
      if (c == '\n') break;
      number += c;
    }
    close(fds[0]);
    if (number.empty()) {
      why_ = "Xvfb is not installed or did not start (apt-get install xvfb)";
      stop();
      return;
    }
    display_ = ":" + number;
  }
  ~Xvfb() { stop(); }
  const std::string& display() const { return display_; }
  const std::string& why() const { return why_; }

 private:
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  pid_t pid_ = -1;
  std::string display_, why_;
};

struct ViewRun {
  int exit_code = -1;
  std::string output;  // stdout + stderr
  std::string log;     // the --log file
};

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  // Mean of channel c over rows [y0, y1) and columns [x0, x1).
  double mean(int c, int y0, int y1, int x0 = 0, int x1 = -1) const {
    if (x1 < 0) x1 = width;
    double s = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) s += rgb[(static_cast<std::size_t>(y) * width + x) * 3 + c];
    return s / ((y1 - y0) * (x1 - x0));
  }
};

Image read_png(const fs::path& p) {
  Image img;
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) return img;
  const auto& spec = in->spec();
  img.width = spec.width;
  img.height = spec.height;
  std::vector<unsigned char> all(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, all.data());
  img.rgb.resize(static_cast<std::size_t>(spec.width) * spec.height * 3);
  for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i)
    for (int c = 0; c < 3; ++c) img.rgb[i * 3 + c] = all[i * spec.nchannels + std::min(c, spec.nchannels - 1)];
  return img;
}

double mean_abs_difference(const Image& a, const Image& b) {
  if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return 1e9;
  double s = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) s += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return s / static_cast<double>(a.rgb.size());
}

class ViewerDisplay : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("skylut_viewer_" + std::to_string(getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Runs `skylut view ARGS` with DISPLAY set to `display` ("" unsets it), in dir_.
  ViewRun view(const std::string& args, const std::string& display) {
    ViewRun r;
    const fs::path out = dir_ / "output.txt", log = dir_ / "view.log";
    fs::remove(log);
    const std::string env = display.empty() ? "env -u DISPLAY " : "env DISPLAY=" + display + " ";
    const std::string cmd = "cd '" + dir_.string() + "' && " + env + "'" SKYLUT_EXE "' view " + args + " --log '" +
                            log.string() + "' > '" + out.string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.output = read_file(out);
    r.log = read_file(log);
    return r;
  }

  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }

  fs::path dir_;
};

#define REQUIRE_DISPLAY(x)                                                  \
  Xvfb x;                                                                   \
  if (x.display().empty()) GTEST_SKIP() << "no X server: " << x.why()
// The viewer draws with the ray-march when no OpenCL device bakes: tests of the tables skip.
#define REQUIRE_BAKES(run)                                                  \
  if ((run).log.find("bake failed") != std::string::npos)                   \
  GTEST_SKIP() << "no OpenCL bake: " << (run).output

TEST_F(ViewerDisplay, OpensDrawsABlueNoonSkyAndClosesCleanly) {
  REQUIRE_DISPLAY(x);
  // Sun 60 deg up, camera looking 40 deg up: the image is sky.
  write("s.json", R"({"events":[{"frame":0,"set":"camera.pitch_deg","value":40}]})");
  const ViewRun r = view("--sun-elevation 60 --frames 3 --script s.json --screenshot noon.png" + kSmall, x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  EXPECT_NE(r.log.find("new tables on screen"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("exit: 3 frames at 128x72"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("] OpenGL "), std::string::npos) << r.log;  // a 3.3+ core context
  const Image img = read_png(dir_ / "noon.png");
  ASSERT_EQ(img.width, 128);
  ASSERT_EQ(img.height, 72);
  const double rr = img.mean(0, 0, 36), g = img.mean(1, 0, 36), b = img.mean(2, 0, 36);
  // Rayleigh's 1/lambda^4: blue > green > red over the upper half (the earth preset's
  // coefficients are 33.1 : 13.6 : 5.8); margins of 10 levels are far outside 8-bit noise.
  EXPECT_GT(b, g + 10) << rr << " " << g << " " << b;
  EXPECT_GT(g, rr + 10) << rr << " " << g << " " << b;
}

TEST_F(ViewerDisplay, SunriseHorizonIsReddish) {
  REQUIRE_DISPLAY(x);
  // Sun 1 deg up in the east, camera on the ground looking east along the horizon.
  write("s.json", R"({"events":[{"frame":0,"set":"camera.pitch_deg","value":0}]})");
  const ViewRun r = view("--sun-elevation 1 --sun-azimuth 90 --frames 2 --script s.json --screenshot rise.png" + kSmall,
                     x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  const Image img = read_png(dir_ / "rise.png");
  ASSERT_EQ(img.height, 72);
  // The band just above the horizon (image centre row 36) away from the sun disc's column:
  // sunlight that crossed ~40 air masses has lost its blue, so red > blue there.
  const double rr = img.mean(0, 28, 35, 0, 40), b = img.mean(2, 28, 35, 0, 40);
  EXPECT_GT(rr, b + 10) << rr << " " << b;
}

TEST_F(ViewerDisplay, GroundInThePlanetsShadowIsLitByTheSky) {
  REQUIRE_DISPLAY(x);
  // The sun 2 deg below the horizon, camera 2 m above the ground looking 60 deg down: no
  // sunlight reaches the ground in view and the 2 m of shadowed air in front of it scatter none,
  // so what the image shows is the sky's light on the ground (ground_sky, the tables' sky
  // irradiance; without it the image is black). With the sun 30 deg below the horizon there is
  // no sky light left (below ground_sky's range): black. Exposure +4 EV. Thresholds: 10 levels
  // and 1 level, far outside 8-bit rounding.
  double level[2];
  for (int night = 0; night < 2; ++night) {
    write("s.json", R"({"events":[{"frame":0,"set":"camera.pitch_deg","value":-60},
                                  {"frame":0,"set":"exposure.ev","value":4}]})");
    const ViewRun r = view(std::string("--sun-elevation ") + (night ? "-30" : "-2") +
                               " --frames 2 --script s.json --screenshot ground.png" + kSmall,
                           x.display());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    REQUIRE_BAKES(r);
    const Image img = read_png(dir_ / "ground.png");
    ASSERT_EQ(img.height, 72);
    level[night] = std::max({img.mean(0, 0, 72), img.mean(1, 0, 72), img.mean(2, 0, 72)});
  }
  std::printf("ground in the shadow, brightest channel's mean level: sun -2 deg %.1f, -30 deg %.1f\n", level[0],
              level[1]);
  EXPECT_GT(level[0], 10.0);
  EXPECT_LT(level[1], 1.0);
}

TEST_F(ViewerDisplay, ScriptedParameterChangeRebakesAndChangesTheImage) {
  REQUIRE_DISPLAY(x);
  // Smutny 2021's typo (blue Rayleigh 5.8e-6 instead of 33.1e-6): the
  // noon sky must lose its blue once the re-baked tables are on screen.
  write("s.json", R"({"events":[
      {"frame":0,"set":"camera.pitch_deg","value":40},
      {"frame":1,"action":"screenshot","path":"before.png"},
      {"frame":2,"set":"rayleigh.scattering_per_m.b","value":5.8e-6},
      {"frame":3,"action":"wait_bake"},
      {"frame":3,"action":"screenshot","path":"after.png"}]})");
  const ViewRun r = view("--sun-elevation 60 --frames 4 --script s.json" + kSmall, x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  EXPECT_NE(r.log.find("rayleigh.scattering_per_m.b = 5.8e-06 (re-bake)"), std::string::npos) << r.log;
  EXPECT_EQ(count(r.log, "new tables on screen"), 2u) << r.log;
  EXPECT_NE(r.output.find("2 bakes"), std::string::npos) << r.output;
  const Image before = read_png(dir_ / "before.png"), after = read_png(dir_ / "after.png");
  ASSERT_EQ(before.height, 72);
  ASSERT_EQ(after.height, 72);
  const double b0 = before.mean(2, 0, 36), r0 = before.mean(0, 0, 36);
  const double b1 = after.mean(2, 0, 36), r1 = after.mean(0, 0, 36);
  EXPECT_GT(b0, r0 + 10);
  // Blue scattering down 5.7x: the blue-red margin must shrink by more than half.
  EXPECT_LT(b1 - r1, 0.5 * (b0 - r0)) << "before " << r0 << "/" << b0 << " after " << r1 << "/" << b1;
}

TEST_F(ViewerDisplay, SceneProfileSwitchRebakesWithItsSwitchesAndStaysBlue) {
  REQUIRE_DISPLAY(x);
  // Noon from the ground, then the static-noon profile's 2D table (its sun is fixed at 30 deg
  // from the zenith, the start sun's 60 deg elevation): re-baked, the program rebuilt with
  // SKYLUT_FIXED_ALTITUDE / SKYLUT_FIXED_SUN, the sky still blue, b > g > r by the margins of
  // the noon test above.
  write("s.json", R"({"events":[
      {"frame":0,"set":"camera.pitch_deg","value":40},
      {"frame":1,"action":"profile:static-noon"},
      {"frame":2,"action":"wait_bake"},
      {"frame":2,"action":"screenshot","path":"noon2d.png"}]})");
  const ViewRun r = view("--sun-elevation 60 --frames 3 --script s.json --no-ui --width 128 --height 72", x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  EXPECT_NE(r.log.find("scene profile static-noon (re-bake)"), std::string::npos) << r.log;
  EXPECT_EQ(count(r.log, "new tables on screen"), 2u) << r.log;
  const Image img = read_png(dir_ / "noon2d.png");
  ASSERT_EQ(img.height, 72);
  const double rr = img.mean(0, 0, 36), g = img.mean(1, 0, 36), b = img.mean(2, 0, 36);
  EXPECT_GT(b, g + 10) << rr << " " << g << " " << b;
  EXPECT_GT(g, rr + 10) << rr << " " << g << " " << b;
}

TEST_F(ViewerDisplay, InvalidValueIsRefusedWithAMessage) {
  REQUIRE_DISPLAY(x);
  write("s.json", R"({"events":[
      {"frame":0,"action":"screenshot","path":"a.png"},
      {"frame":1,"set":"top_radius_m","value":1e6},
      {"frame":1,"set":"view.mode","value":7},
      {"frame":1,"set":"raymarch.view_steps","value":512},
      {"frame":1,"set":"raymarch.light_steps","value":256},
      {"frame":2,"action":"wait_bake"},
      {"frame":2,"action":"screenshot","path":"b.png"},
      {"frame":3,"action":"quit"}]})");
  // The quit action ends the run after its frame, long before --frames: exit 0 with the summary.
  const ViewRun r = view("--frames 1000 --script s.json" + kSmall, x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.log.find("exit: 4 frames"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("refused: edit: top_radius_m = 1000000 is out of range; allowed: top_radius_m > bottom_radius_m"),
            std::string::npos)
      << r.log;
  EXPECT_NE(r.log.find("refused: view.mode = 7 is out of range"), std::string::npos) << r.log;
  // 512 x 256 ray-march steps need 512 x 258 + 1 loop passes, beyond llvmpipe's 65535
  // (skylut/render/raymarch_limits.hpp): refused; 512 x 8 is within it and accepted.
  EXPECT_NE(r.log.find("raymarch.view_steps = 512"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("refused: raymarch.light_steps = 256: "), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("LP_MAX_TGSI_LOOP_ITERATIONS"), std::string::npos) << r.log;
  EXPECT_EQ(count(r.log, "re-bake requested"), 0u) << r.log;
  // Nothing changed on screen: the same pixels (same tables, same view).
  EXPECT_EQ(mean_abs_difference(read_png(dir_ / "a.png"), read_png(dir_ / "b.png")), 0.0);
}

TEST_F(ViewerDisplay, RaymarchAndErrorViews) {
  REQUIRE_DISPLAY(x);
  write("s.json", R"({"events":[
      {"frame":0,"set":"camera.pitch_deg","value":20},
      {"frame":0,"action":"screenshot","path":"lut.png"},
      {"frame":1,"set":"view.mode","value":1},
      {"frame":1,"action":"screenshot","path":"march.png"},
      {"frame":2,"set":"view.mode","value":2},
      {"frame":2,"action":"screenshot","path":"error.png"}]})");
  const ViewRun r = view("--sun-elevation 30 --frames 3 --script s.json" + kSmall, x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  const Image lut = read_png(dir_ / "lut.png"), march = read_png(dir_ / "march.png"), err = read_png(dir_ / "error.png");
  // Smutny 2021's 16 x 8 ray-march is 1.6 % off (median, docs/glsl_api.md) and the small tables
  // a few %: after the tone curve and sRGB that is a few levels of 255 on average; 8 allows
  // for both and still fails for a wrong frame, a wrong sun or a missing sky.
  EXPECT_LT(mean_abs_difference(lut, march), 8.0);
  // The error view is a false-colour map, not the sky.
  EXPECT_GT(mean_abs_difference(lut, err), 20.0);
}

// Mode "skyview": the same tables through the per-frame sky-view texture. Inside the
// atmosphere its bilinear lookup reproduces the tables' to float rounding (max 4e-6 relative,
// tests/test_skyview_vulkan.cpp), far below one level of 255 after the tone curve; the ground
// and the sun disc come from the same transmittance lookups. Bound 0.5 (of 255) on the mean:
// a wrong texel layout or a missing build pass is tens. The build's time is reported apart.
TEST_F(ViewerDisplay, SkyViewModeMatchesTheTables) {
  REQUIRE_DISPLAY(x);
  write("s.json", R"({"events":[
      {"frame":0,"set":"camera.pitch_deg","value":20},
      {"frame":0,"action":"screenshot","path":"lut.png"},
      {"frame":1,"set":"view.mode","value":3},
      {"frame":2,"action":"screenshot","path":"skyview.png"}]})");
  const ViewRun r = view("--sun-elevation 30 --frames 3 --script s.json" + kSmall, x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  EXPECT_LT(mean_abs_difference(read_png(dir_ / "lut.png"), read_png(dir_ / "skyview.png")), 0.5);
  EXPECT_NE(r.output.find("median sky-view build"), std::string::npos) << r.output;
}

TEST_F(ViewerDisplay, SavesTheAtmosphereAndBakesADirectory) {
  REQUIRE_DISPLAY(x);
  write("s.json", R"({"events":[
      {"frame":0,"set":"mie.phase.g","value":0.7},
      {"frame":0,"action":"save_atmosphere","path":"edited.json"},
      {"frame":0,"action":"bake_directory","path":"baked"},
      {"frame":1,"action":"wait_bake"}]})");
  const ViewRun r = view("--frames 2 --script s.json" + kSmall, x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  const skylut::atmosphere::Atmosphere saved = skylut::atmosphere::load_atmosphere_file(dir_ / "edited.json");
  skylut::atmosphere::Atmosphere expected = skylut::atmosphere::preset_atmosphere("earth");
  expected.mie_phase.g = 0.7;
  EXPECT_EQ(saved, expected);
  EXPECT_NO_THROW(skylut::lut_formats::check_directory(dir_ / "baked"));
  const skylut::lut_formats::Manifest m = skylut::lut_formats::read_manifest(dir_ / "baked");
  EXPECT_EQ(skylut::atmosphere::parse_atmosphere_json(m.atmosphere_json, "manifest"), expected);
  // No temporaries left behind by the atomic writes.
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

// The panel's switches, as the script drives them: ozone off takes the absorbing layer out of
// the atmosphere (saved without it) and re-bakes, on restores exactly the preset's layer;
// multiple scattering approx bakes the multiple component (scattering_multiple.exr, with its method).
TEST_F(ViewerDisplay, OzoneAndMultipleScatteringSwitchesRebake) {
  REQUIRE_DISPLAY(x);
  write("s.json", R"({"events":[
      {"frame":0,"action":"ozone:off"},
      {"frame":0,"action":"save_atmosphere","path":"no_ozone.json"},
      {"frame":1,"action":"ozone:on"},
      {"frame":1,"action":"multiple:approx"},
      {"frame":1,"action":"save_atmosphere","path":"ozone.json"},
      {"frame":1,"action":"bake_directory","path":"approx"},
      {"frame":2,"action":"wait_bake"}]})");
  const ViewRun r = view("--frames 3 --script s.json" + kSmall, x.display());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  REQUIRE_BAKES(r);
  EXPECT_NE(r.log.find("ozone off (re-bake)"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("ozone on (re-bake)"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("multiple scattering approx (re-bake)"), std::string::npos) << r.log;
  const skylut::atmosphere::Atmosphere earth = skylut::atmosphere::preset_atmosphere("earth");
  ASSERT_TRUE(earth.absorption.present);
  skylut::atmosphere::Atmosphere without = skylut::atmosphere::load_atmosphere_file(dir_ / "no_ozone.json");
  EXPECT_FALSE(without.absorption.present);
  without.absorption = earth.absorption;
  EXPECT_EQ(without, earth);
  EXPECT_EQ(skylut::atmosphere::load_atmosphere_file(dir_ / "ozone.json"), earth);
  EXPECT_NO_THROW(skylut::lut_formats::check_directory(dir_ / "approx"));
  EXPECT_EQ(skylut::lut_formats::read_table_metadata(dir_ / "approx" / skylut::lut_formats::kScatteringMultipleFile)
                .multiple_scattering,
            "approx");

  // Started on that directory, the viewer keeps its method for what it bakes.
  write("again.json", R"({"events":[
      {"frame":0,"action":"bake_directory","path":"again"},
      {"frame":1,"action":"wait_bake"}]})");
  const ViewRun again = view("--lut approx --frames 2 --script again.json" + kSmall, x.display());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(skylut::lut_formats::read_table_metadata(dir_ / "again" / skylut::lut_formats::kScatteringMultipleFile)
                .multiple_scattering,
            "approx");
}

TEST_F(ViewerDisplay, NoDisplayIsReportedNotCrashed) {
  const ViewRun r = view("--frames 1" + kSmall, "");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no display"), std::string::npos) << r.output;
}

TEST_F(ViewerDisplay, BadInputExitsTwoNamingTheProblem) {
  ViewRun r = view("--mode fast", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--mode = 'fast' is not one of lut, raymarch, error, skyview"), std::string::npos) << r.output;
  write("bad.json", R"({"events":[{"frame":0,"set":"rayleigh.colour","value":1}]})");
  r = view("--script bad.json", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.json: events[0].set = \"rayleigh.colour\" is not a parameter"), std::string::npos)
      << r.output;
  r = view("--lut no_such_dir", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--lut = 'no_such_dir' is not a directory"), std::string::npos) << r.output;
  r = view("--size-scattering 16x32", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--size-scattering = '16x32' is not RxMUxMU_SxNU"), std::string::npos) << r.output;
  r = view("--preset venus", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown preset 'venus'"), std::string::npos) << r.output;
  r = view("--help", "");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--script"), std::string::npos);
}

}  // namespace
