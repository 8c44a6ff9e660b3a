// Inputs that float32 arithmetic cannot carry, and reference threads the system cannot start,
// refused through the executable (exit 2 for the value, exit 1 for a resource failure) rather
// than NaN or Inf output with exit 0, or SIGABRT.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {

using nlohmann::json;
using skylut::test::CmdResult;
using skylut::test::contains;
namespace fs = std::filesystem;

class CliFloat32 : public skylut::test::CliTest {
 protected:
  // The earth preset, changed by `edit`, written to dir_/NAME.json; returns " --atmosphere PATH".
  template <class Edit>
  std::string atmosphere(const std::string& name, Edit edit) {
    json doc = json::parse(run("preset earth").out);
    edit(doc);
    return " --atmosphere '" + write(name + ".json", doc.dump()).string() + "'";
  }
};

const std::string kGeometry = " --altitude 0 --view-zenith 80 --sun-zenith 30 --azimuth 0";
const std::string kRender =
    " --width 8 --height 8 --projection fisheye --camera-altitude 10 --sun-zenith 30";

TEST_F(CliFloat32, RenderInMemoryAtmosphereIsValidatedLikeBake) {
  // Before: a 1e-300 m planet (or Rayleigh 1e300) rendered NaN pixels with exit 0.
  const std::string tiny = atmosphere("tiny", [](json& d) {
    d["bottom_radius_m"] = 1e-300;
    d["top_radius_m"] = 100000;
  });
  const std::string dense = atmosphere("dense", [](json& d) {
    d["rayleigh"]["scattering_per_m"] = {1e300, 1e300, 1e300};
  });
  for (const auto& [atm, field] : {std::pair{tiny, "bottom_radius_m = 1e-300"},
                                   std::pair{dense, "rayleigh.extinction_per_m[0] = 1e+300"}}) {
    for (const char* method : {"raymarch", "lut"}) {
      const CmdResult r = run("render -q --method " + std::string(method) + atm + kRender + " --out '" +
                              (dir_ / "sky.exr").string() + "'");
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_TRUE(contains(r.err, field)) << r.err;
      EXPECT_TRUE(contains(r.err, "is out of range")) << r.err;
      EXPECT_FALSE(fs::exists(dir_ / "sky.exr"));
    }
    const CmdResult baked = run("bake -q" + atm + " --out '" + (dir_ / "lut").string() + "'");
    EXPECT_EQ(baked.exit_code, 2) << baked.err;  // the same refusal, before any kernel
    EXPECT_TRUE(contains(baked.err, field)) << baked.err;
    EXPECT_FALSE(fs::exists(dir_ / "lut"));
  }
}

TEST_F(CliFloat32, SolarIrradianceBeyondFloat32IsRefused) {
  // Before: 1e39 gave "lut_radiance":[null,...] and all-Inf render pixels with exit 0.
  const std::string sun = atmosphere("sun", [](json& d) { d["solar_irradiance"] = {1e39, 1e39, 1e39}; });
  for (const std::string& command : {"eval" + sun + kGeometry,
                                     "render -q --method raymarch" + sun + kRender + " --out '" +
                                         (dir_ / "sky.exr").string() + "'"}) {
    const CmdResult r = run(command);
    EXPECT_EQ(r.exit_code, 2) << command << '\n' << r.err;
    EXPECT_TRUE(contains(r.err, "solar_irradiance[0] = 1e+39 is out of range")) << r.err;
    EXPECT_TRUE(contains(r.err, "2^74")) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST_F(CliFloat32, PhaseAsymmetryThatRoundsToOneIsRefused) {
  // Before: g = 0.99999999 became 1.0f; the phase was 0 / 0 and eval --lut printed
  // "lut_mie": null with lut_rel_error 0.
  const std::string g = atmosphere("g", [](json& d) { d["mie"]["phase"]["g"] = 0.99999999; });
  for (const std::string& command : {"eval" + g + kGeometry, "bake -q" + g + " --out '" + (dir_ / "lut").string() + "'"}) {
    const CmdResult r = run(command);
    EXPECT_EQ(r.exit_code, 2) << command << '\n' << r.err;
    EXPECT_TRUE(contains(r.err, "mie.phase.g = 0.99999999 is out of range")) << r.err;
    EXPECT_TRUE(contains(r.err, "1 - 2^-16")) << r.err;
  }
}

TEST_F(CliFloat32, PlanetTooLargeForFloat32IsRefusedNamingPrecision) {
  // A 1e18 m planet with a 100 km atmosphere: float32 spacing there is 6.9e10 m.
  const std::string big = atmosphere("big", [](json& d) {
    d["bottom_radius_m"] = 1e18;
    d["top_radius_m"] = 1e18 + 1e5;
  });
  const CmdResult r = run("bake -q" + big + " --out '" + (dir_ / "lut").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "float32 precision cannot resolve")) << r.err;
}

TEST_F(CliFloat32, ThreadCountBeyondTheCapIsRefused) {
  // Before: --threads 50000 aborted with SIGABRT (a thread failed to start while others
  // were joinable).
  const std::string cap = std::to_string(4 * std::max(1u, std::thread::hardware_concurrency()));
  for (const std::string& command : {"eval --preset earth --threads 50000" + kGeometry,
                                     "render -q --preset earth --method raymarch --compare --threads 50000" +
                                         kRender + " --out '" + (dir_ / "sky.exr").string() + "'"}) {
    const CmdResult r = run(command);
    EXPECT_EQ(r.exit_code, 2) << command << '\n' << r.err;
    EXPECT_TRUE(contains(r.err, "--threads 50000: must be in [0, " + cap + "]")) << r.err;
  }
}

TEST_F(CliFloat32, ThreadsThatCannotStartFailCleanly) {
  // Under an address-space limit the 8 MiB thread stacks cannot all be mapped: the command
  // must exit 1 naming the thread, never abort (exit 134). The limits are measured: on this
  // project's 2-core machine 60 and 80 MB failed at threads 4 and 6, 100 MB sometimes passed.
  const unsigned threads = std::min(8u, 4 * std::max(1u, std::thread::hardware_concurrency()));
  write("g.csv", "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,80,30,0\n10,80,30,0\n"
                 "20,80,30,0\n30,80,30,0\n40,80,30,0\n50,80,30,0\n60,80,30,0\n70,80,30,0\n");
  int refused = 0;
  for (int limit_kb : {60000, 80000, 120000}) {
    const CmdResult r = run_shell("ulimit -v " + std::to_string(limit_kb) + "; '" + std::string(SKYLUT_EXE) +
                                  "' eval -q --preset earth --input '" + (dir_ / "g.csv").string() +
                                  "' --threads " + std::to_string(threads));
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << limit_kb << " kB: exit " << r.exit_code << '\n' << r.err;
    EXPECT_FALSE(contains(r.err, "terminate")) << r.err;
    if (r.exit_code == 1) {
      ++refused;
      EXPECT_TRUE(contains(r.err, "could not start reference thread")) << r.err;
      EXPECT_TRUE(r.out.empty()) << r.out;  // no partial output
    }
  }
  if (refused == 0) GTEST_SKIP() << "every thread started under each limit tried";
}

}  // namespace
