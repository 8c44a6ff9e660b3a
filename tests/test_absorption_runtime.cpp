// The absorbing layer (ozone) in the two float32 single-scattering paths: the OpenCL tables
// (sampled by the CPU sampler) and the GLSL ray-march on Vulkan, each against the reference
// with the layer. The layer's own effect is measured too, so a path that ignored it would fail.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace {
using namespace skylut;

atmosphere::Atmosphere with_ozone() {
  atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth-single");
  a.absorption.present = true;
  a.absorption.extinction_per_m = {0.650e-6, 1.881e-6, 0.085e-6};  // Bruneton 2017, Hillaire 2020
  a.absorption.density = {atmosphere::DensityType::tent, 8000.0, 25000.0, 15000.0};
  return a;
}

double p99(std::vector<double> e) {
  std::sort(e.begin(), e.end());
  return e.empty() ? 0.0 : e[std::min(e.size() - 1, static_cast<std::size_t>(0.99 * double(e.size())))];
}
double median(std::vector<double> e) {
  std::sort(e.begin(), e.end());
  return e.empty() ? 0.0 : e[e.size() / 2];
}

double rel(double got, double want) { return std::abs(got - want) / std::abs(want); }

struct OzoneCase {
  atmosphere::Atmosphere atmosphere = with_ozone();
  std::vector<reference::Geometry> set;
  std::vector<reference::SkySample> with, without;  // reference with and without the layer
  std::vector<double> ozone_effect;                  // |with / without - 1|, sun up
  std::string skip;
  generator::BakedTables baked;
};

OzoneCase& ozone_case() {
  static OzoneCase s = [] {
    OzoneCase x;
    try {
      x.baked = generator::OpenClGenerator().bake(x.atmosphere, generator::BakeOptions{});
    } catch (const generator::GeneratorError& e) {
      x.skip = std::string("no OpenCL device: ") + e.what();
      return x;
    }
    x.set = reference::accuracy_geometry_set(x.atmosphere.bottom_radius_m, x.atmosphere.thickness_m(), 2000);
    const reference::ReferenceIntegrator ref(x.atmosphere, reference::ReferenceOptions{1e-6});
    const reference::ReferenceIntegrator plain(atmosphere::preset_atmosphere("earth-single"),
                                               reference::ReferenceOptions{1e-6});
    x.with = reference::evaluate_batch(ref, x.set);
    x.without = reference::evaluate_batch(plain, x.set);
    for (std::size_t i = 0; i < x.set.size(); ++i)
      if (x.set[i].sun_zenith_deg <= 90.0 && x.with[i].radiance[1] > 0.0)
        x.ozone_effect.push_back(std::abs(x.with[i].radiance[1] / x.without[i].radiance[1] - 1.0));
    return x;
  }();
  return s;
}

// The tables with ozone meet the sun-up targets of docs/accuracy.md (median <= 0.2 %,
// p99 <= 1 %) against the reference with ozone; the tent's kinks are not cut in the kernels,
// and this is the measurement that shows it costs nothing visible.
TEST(AbsorptionRuntime, OpenClTablesMeetTheSunUpTargets) {
  OzoneCase& s = ozone_case();
  if (!s.skip.empty()) GTEST_SKIP() << s.skip;
  const auto sampler = runtime_cpp::CpuSampler(s.atmosphere, s.baked.transmittance, s.baked.scattering);
  std::vector<double> e;
  for (std::size_t i = 0; i < s.set.size(); ++i) {
    const auto& g = s.set[i];
    if (g.sun_zenith_deg > 90.0 || !(s.with[i].radiance[1] > 0.0)) continue;
    const auto lut = sampler.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    double worst = 0.0;
    for (int c = 0; c < 3; ++c)
      if (s.with[i].radiance[c] > 0.0) worst = std::max(worst, rel(lut.radiance[c], s.with[i].radiance[c]));
    e.push_back(worst);
  }
  std::printf("tables with ozone, sun up (%zu geometries): median %.4g %%, p99 %.4g %%; ozone's own effect in green: "
              "median %.4g %%, p99 %.4g %%\n",
              e.size(), 100 * median(e), 100 * p99(e), 100 * median(s.ozone_effect), 100 * p99(s.ozone_effect));
  EXPECT_LE(median(e), 0.002);
  EXPECT_LE(p99(e), 0.01);
  EXPECT_GT(median(s.ozone_effect), 2.0 * median(e));  // a sampler without the layer would fail
}

// The GLSL ray-march with ozone converges to the reference with ozone as it does without
// (tests/test_runtime_vulkan.cpp: p99 below 2 % at 256 x 64).
TEST(AbsorptionRuntime, GlslRaymarchIncludesTheLayer) {
  OzoneCase& s = ozone_case();
  if (!s.skip.empty()) GTEST_SKIP() << s.skip;
  std::optional<vulkan::ComputeContext> context;
  try {
    context.emplace(vulkan::ComputeContext::create());
  } catch (const vulkan::VulkanUnavailable& e) {
    GTEST_SKIP() << "no Vulkan device: " << e.what();
  }
  render::GpuSky sky(*context, runtime_cpp::make_engine_tables(s.atmosphere, s.baked.transmittance, s.baked.scattering));
  std::vector<render::SkyQuery> q;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < s.set.size(); ++i) {
    const auto& g = s.set[i];
    if (g.sun_zenith_deg > 90.0 || !(s.with[i].radiance[1] > 0.0)) continue;
    const double d = std::numbers::pi / 180.0, vz = g.view_zenith_deg * d, sz = g.sun_zenith_deg * d,
                 az = g.azimuth_deg * d;
    q.push_back({static_cast<float>(g.altitude_m), static_cast<float>(std::cos(vz)), static_cast<float>(std::cos(sz)),
                 static_cast<float>(std::clamp(std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az),
                                               -1.0, 1.0)),
                 render::kWholeRay});
    index.push_back(i);
  }
  const auto run = sky.evaluate(q, {.method = render::Method::raymarch, .view_steps = 256, .light_steps = 64});
  std::vector<double> e, e_without;
  for (std::size_t k = 0; k < q.size(); ++k) {
    e.push_back(rel(run.results[k].radiance[1], s.with[index[k]].radiance[1]));
    e_without.push_back(rel(run.results[k].radiance[1], s.without[index[k]].radiance[1]));
  }
  std::printf("ray-march 256 x 64 with ozone, green, sun up: median %.4g %%, p99 %.4g %% (against the sky without "
              "ozone: median %.4g %%)\n",
              100 * median(e), 100 * p99(e), 100 * median(e_without));
  EXPECT_LT(p99(e), 0.02);
  EXPECT_LT(median(e), 0.5 * median(e_without));  // it is the layer's sky it converges to
}

}  // namespace
