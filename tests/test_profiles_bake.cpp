// Every built-in scene profile (docs/profiles.md) bakes, validates, samples inside its domain
// within its measured error, leaves out what it drops, clamps outside its domain as documented,
// and samples the same on the GPU (GLSL runtime with the profile's switches) as on the CPU.
// Labels opencl (bakes with PoCL) and vulkan (the GPU comparison; skipped without a device).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/lut_formats/exr_table_reader.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/scene_profiles/scene_profile.hpp"

namespace {
using namespace skylut;
namespace fs = std::filesystem;

// Radiance relative error with the sun above the horizon (lit reference), over 10,000
// geometries inside each profile's domain with its default sizes (docs/benchmarks.md "Scene
// profiles", `skylut accuracy`): median / p99 measured. The bounds are twice these: 400
// geometries sample the same distribution, and their median and 99th percentile scatter by
// well under 2x (binomial spread of the 4th-largest of 400).
struct Expected {
  double median, p99;
};
const std::map<std::string, Expected> kMeasured = {
    {"full", {7.5e-4, 4.7e-3}},   {"space", {7.5e-4, 4.7e-3}},      {"ground", {6.5e-4, 3.7e-3}},
    {"flight", {7.2e-4, 3.3e-3}}, {"static-noon", {5.2e-5, 2.0e-4}}, {"no-mie", {7.3e-4, 4.4e-3}},
};

struct Baked {
  fs::path dir;
  scene_profiles::SceneProfile profile;
  std::string skip;
};

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("skylut_profiles_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

const Baked& baked(const std::string& name) {
  static std::map<std::string, Baked> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Baked b;
  b.profile = scene_profiles::builtin_profile(name);
  b.dir = scratch() / name;
  try {
    const atmosphere::Atmosphere earth = atmosphere::preset_atmosphere("earth");
    generator::bake_to_directory(earth, generator::apply_profile(generator::BakeOptions{}, b.profile, earth), b.dir);
  } catch (const generator::GeneratorError& e) {
    b.skip = std::string("no OpenCL device: ") + e.what();
  }
  return cache[name] = b;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size())))];
}

class Profiles : public ::testing::TestWithParam<std::string> {};

TEST_P(Profiles, BakesValidatesAndSamplesInsideItsDomainWithinItsMeasuredError) {
  const Baked& b = baked(GetParam());
  if (!b.skip.empty()) GTEST_SKIP() << b.skip;
  ASSERT_NO_THROW(lut_formats::check_directory(b.dir));
  const runtime_cpp::CpuSampler sampler = runtime_cpp::CpuSampler::load(b.dir);
  const lut_formats::TableMetadata& m = *sampler.scattering_metadata();
  const atmosphere::Atmosphere& a = sampler.atmosphere();
  // The domain is recorded in the tables and the manifest.
  const scene_profiles::Range h = b.profile.altitudes(a);
  EXPECT_EQ(m.altitude_min_m, h.min);
  EXPECT_EQ(m.altitude_top_m(), h.max);
  EXPECT_EQ(m.sun_zenith_min_deg, b.profile.sun_zenith_deg.min);
  EXPECT_EQ(m.sun_zenith_max_deg, b.profile.sun_zenith_deg.max);
  EXPECT_TRUE(lut_formats::compatible_profiles(lut_formats::read_manifest(b.dir).profile_json, scene_profiles::profile_to_json(b.profile)));

  const auto set = reference::domain_geometry_set(a.bottom_radius_m, h.min, h.max, b.profile.sun_zenith_deg.min,
                                       std::min(b.profile.sun_zenith_deg.max, 90.0), 400);
  const reference::ReferenceIntegrator ref(a, reference::ReferenceOptions{1e-6});  // estimate << the bounds below
  const auto refs = reference::evaluate_batch(ref, set);
  std::vector<double> errors;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto& g = set[i];
    const runtime_cpp::SampledSky s = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    EXPECT_FALSE(s.altitude_outside_domain || s.sun_outside_domain) << g.altitude_m << " " << g.sun_zenith_deg;
    double e = 0.0;
    bool lit = false;
    for (int c = 0; c < 3; ++c) {
      const double want = (m.rayleigh ? refs[i].rayleigh[c] : 0.0) + (m.mie ? refs[i].mie[c] : 0.0);
      if (want > 0.0) {
        lit = true;
        e = std::max(e, std::abs(s.radiance[c] - want) / want);
      }
    }
    if (lit) errors.push_back(e);
  }
  ASSERT_GT(errors.size(), 150u);
  const Expected& x = kMeasured.at(GetParam());
  EXPECT_LE(quantile(errors, 0.5), 2.0 * x.median);
  EXPECT_LE(quantile(errors, 0.99), 2.0 * x.p99);
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, Profiles,
                         ::testing::Values("full", "space", "ground", "flight", "static-noon", "no-mie"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(ProfileTables, DroppedAxesAndChannelsAreAbsentFromTheFiles) {
  const Baked& noon = baked("static-noon");
  if (!noon.skip.empty()) GTEST_SKIP() << noon.skip;
  // Read with the header-only reader, as an engine would: a 2D table over view directions.
  const auto s = lut_formats::exr_reader::read_table_file((noon.dir / lut_formats::kScatteringRayleighFile).string());
  EXPECT_EQ(s.size_r, 1);
  EXPECT_EQ(s.size_mu_s, 1);
  EXPECT_EQ(s.width, s.size_nu);
  EXPECT_EQ(s.height, s.size_mu);
  EXPECT_LT(s.pixels.size() * sizeof(float), std::size_t(1) << 20);  // under 1 MiB
  const Baked& no_mie = baked("no-mie");
  const auto r = lut_formats::exr_reader::read_table_file((no_mie.dir / lut_formats::kScatteringRayleighFile).string());
  EXPECT_EQ(r.channels, (std::vector<std::string>{"R", "G", "B"}));
  EXPECT_FALSE(r.mie);
  EXPECT_FALSE(fs::exists(no_mie.dir / lut_formats::kScatteringMieFile));  // no empty Mie file
  const runtime_cpp::EngineTables t = runtime_cpp::load_engine_tables(no_mie.dir);
  EXPECT_FALSE(t.scattering_mie.has_value());
  EXPECT_NE(std::find(t.glsl_defines.begin(), t.glsl_defines.end(), "SKYLUT_NO_MIE"), t.glsl_defines.end());
  const Baked& only_t = baked("transmittance-only");
  EXPECT_TRUE(fs::exists(only_t.dir / lut_formats::kTransmittanceFile));
  EXPECT_FALSE(fs::exists(only_t.dir / lut_formats::kScatteringRayleighFile));
  EXPECT_FALSE(fs::exists(only_t.dir / lut_formats::kScatteringMieFile));
  const auto defines = runtime_cpp::load_engine_tables(noon.dir).glsl_defines;
  for (const char* d : {"SKYLUT_FIXED_ALTITUDE", "SKYLUT_FIXED_SUN", "SKYLUT_CAMERA_INSIDE"})
    EXPECT_NE(std::find(defines.begin(), defines.end(), d), defines.end()) << d;
}

TEST(ProfileTables, QueriesOutsideTheDomainAreClampedAndFlagged) {
  const Baked& b = baked("ground");
  if (!b.skip.empty()) GTEST_SKIP() << b.skip;
  const runtime_cpp::CpuSampler sampler = runtime_cpp::CpuSampler::load(b.dir);
  // A camera at 5 km gets the scattering of the domain's top (2 km) along the same direction
  // ("Domain": the altitude is clamped), and is flagged; the transmittance is its own.
  std::array<float, 3> r5{}, m5{}, r2{}, m2{};
  const float mu = 0.3f, mu_s = 0.6f, nu = 0.5f;
  sampler.scattering(5000.0f, mu, mu_s, nu, false, r5, m5);
  sampler.scattering(2000.0f, mu, mu_s, nu, false, r2, m2);
  EXPECT_EQ(r5, r2);
  EXPECT_EQ(m5, m2);
  const runtime_cpp::SampledSky above = sampler.sample(5000.0, 60.0, 40.0, 30.0);
  EXPECT_TRUE(above.altitude_outside_domain);
  EXPECT_FALSE(above.sun_outside_domain);
  const runtime_cpp::SampledSky inside = sampler.sample(1500.0, 60.0, 40.0, 30.0);
  EXPECT_FALSE(inside.altitude_outside_domain);
  const runtime_cpp::SampledSky twilight = sampler.sample(100.0, 60.0, 95.0, 30.0);
  EXPECT_TRUE(twilight.sun_outside_domain);
  for (double v : twilight.radiance) EXPECT_TRUE(std::isfinite(v) && v >= 0.0);
}

TEST(ProfileTables, GpuRuntimeWithTheProfileSwitchesEqualsTheCpuSampler) {
  std::optional<vulkan::ComputeContext> context;
  try {
    context.emplace(vulkan::ComputeContext::create());
  } catch (const vulkan::VulkanUnavailable& e) {
    GTEST_SKIP() << "no Vulkan device: " << e.what();
  }
  for (const char* name : {"ground", "static-noon", "no-mie"}) {
    const Baked& b = baked(name);
    if (!b.skip.empty()) GTEST_SKIP() << b.skip;
    const runtime_cpp::CpuSampler cpu = runtime_cpp::CpuSampler::load(b.dir);
    const lut_formats::TableMetadata& m = *cpu.scattering_metadata();
    render::GpuSky sky(*context, runtime_cpp::load_engine_tables(b.dir));
    const auto set = reference::domain_geometry_set(cpu.atmosphere().bottom_radius_m, m.altitude_min_m, m.altitude_top_m(),
                                         m.sun_zenith_min_deg, std::min(m.sun_zenith_max_deg, 90.0), 500);
    std::vector<render::SkyQuery> q;
    const double k = std::numbers::pi / 180.0;
    for (const auto& g : set) {
      const double vz = g.view_zenith_deg * k, sz = g.sun_zenith_deg * k, az = g.azimuth_deg * k;
      q.push_back({float(g.altitude_m), float(std::cos(vz)), float(std::cos(sz)),
                   float(std::clamp(std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az), -1.0, 1.0)),
                   render::kWholeRay});
    }
    const auto run = sky.evaluate(q, render::QueryOptions{});
    double worst = 0.0;
    for (std::size_t i = 0; i < set.size(); ++i) {
      const auto& g = set[i];
      const runtime_cpp::SampledSky s = cpu.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
      for (int c = 0; c < 3; ++c) {
        const double want = s.radiance[c], got = run.results[i].radiance[c];
        if (want > 1e-30) worst = std::max(worst, std::abs(got - want) / want);
      }
    }
    // 1e-4: the bound of tests/test_runtime_vulkan.cpp, derived from lavapipe's exp (132 ulp)
    // and pow (18 ulp) errors; the full tables measure 1.1e-5 there, these at most 5.1e-6.
    std::printf("%s: GLSL against the CPU sampler, max %.2e\n", name, worst);
    EXPECT_LE(worst, 1e-4) << name;
  }
}

}  // namespace
