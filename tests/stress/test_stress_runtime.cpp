// Stress suite, part 4: the GLSL runtime (runtime_glsl/) on Vulkan — lavapipe here — at every
// parameter extreme and the geometry extremes (docs/testing.md), against the CPU sampler that
// tests/stress/test_stress_tables.cpp holds to the invariants and the seam. Small tables per
// parameter set, baked in-process on OpenCL. Labels `stress`, `vulkan`, `opencl`; skips with a
// message where either device is missing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"
#include "skylut_math/shared_math.hpp"
#include "stress_bake.hpp"
#include "stress_tables.hpp"

namespace {
using namespace skylut;
using namespace skylut::stress;
using render::Method;

constexpr double u = 0x1p-24;  // float32 unit roundoff

struct Device {
  std::optional<vulkan::ComputeContext> context;
  std::string skip;
};
Device& device() {
  static Device d = [] {
    Device x;
    try {
      x.context.emplace(vulkan::ComputeContext::create());
    } catch (const vulkan::VulkanUnavailable& e) {
      x.skip = std::string("no Vulkan device: ") + e.what();
    }
    return x;
  }();
  return d;
}

#define REQUIRE_DEVICES()                                                      \
  if (!device().context) GTEST_SKIP() << device().skip;                        \
  if (!stress_generator().generator) GTEST_SKIP() << stress_generator().skip

// The cosines exactly as CpuSampler::sample computes them (double, rounded to float), so both
// samplers see identical inputs (as tests/test_runtime_vulkan.cpp).
render::SkyQuery query_of(const reference::Geometry& g, float distance = render::kWholeRay) {
  const double vz = radians(g.view_zenith_deg), sz = radians(g.sun_zenith_deg), az = radians(g.azimuth_deg);
  return {float(g.altitude_m), float(std::cos(vz)), float(std::cos(sz)),
          float(std::clamp(std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az), -1.0, 1.0)),
          distance};
}

double rel(double got, double want, double floor) { return std::abs(got - want) / std::max(std::abs(want), floor); }

// Whether the ground decision of (h, mu) is a matter of rounding: |D| within the float rounding
// band of the discriminant (tests/stress/test_stress_shared_math.cpp derives 8u (b^2 + c)).
bool decision_in_rounding_band(const atmosphere::Atmosphere& a, float h, float mu) {
  const double R = float(a.bottom_radius_m), hh = std::max(double(h), 0.0), b = (R + hh) * mu, c = hh * (2 * R + hh);
  return std::abs(b * b - c) <= 8 * u * (b * b + c);
}

class StressRuntime : public ::testing::TestWithParam<std::string> {};

TEST_P(StressRuntime, GlslRuntimeAtGeometryExtremes) {
  REQUIRE_DEVICES();
  const ParameterSet set = parameter_set(GetParam());
  const atmosphere::Atmosphere& a = set.atmosphere;
  const generator::BakedTables b = stress_generator().generator->bake(a, small_bake_options());
  const runtime_cpp::CpuSampler cpu(a, b.transmittance, b.scattering);
  render::GpuSky sky(*device().context, runtime_cpp::make_engine_tables(a, b.transmittance, b.scattering));
  const std::vector<Case> grid = stress_grid(a);

  // The seam queries of the CPU test as well: altitude-slice centres of the transmittance
  // table, 1e-6 rad above and below the horizon, sun at 60 deg and 96 deg.
  std::vector<reference::Geometry> geometries;
  std::vector<std::string> what;
  for (const Case& c : grid) {
    geometries.push_back(c.geometry);
    what.push_back(c.what);
  }
  const auto rows = lut_formats::view_texels(a, b.transmittance->meta.size_r, b.transmittance->meta.size_mu);
  for (int ir = 0; ir < b.transmittance->meta.size_r; ++ir) {
    const double h = rows[std::size_t(ir) * b.transmittance->meta.size_mu].altitude_m;
    const double vz = degrees(std::acos(horizon_mu(a.bottom_radius_m, h)));
    for (double dz : {-degrees(1e-6), degrees(1e-6)})
      for (double sz : {60.0, 96.0}) {
        geometries.push_back({h, vz + dz, sz, 0.0});
        what.push_back("seam slice " + std::to_string(ir) + (dz > 0 ? " ground" : " sky") + " sun " + std::to_string(sz));
      }
  }
  std::vector<render::SkyQuery> queries;
  for (const reference::Geometry& g : geometries) queries.push_back(query_of(g));
  std::vector<runtime_cpp::SampledSky> want;
  for (const reference::Geometry& g : geometries)
    want.push_back(cpu.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg));
  const runtime_cpp::SampledSky noon = cpu.sample(0, 0, 0, 0);

  std::size_t checks = 0;
  for (Method method : {Method::lut, Method::lut_manual}) {
    // Compiled with SKYLUT_COMPENSATED_GROUND: the ground distances the CPU sampler computes
    // (without it a grazing ground ray's distance differs by the plain discriminant's rounding,
    // up to 1.1e-3 in transmittance here: tests/test_runtime_vulkan.cpp measures that case).
    const auto run = sky.evaluate(queries, {.method = method, .compensated_ground = true});
    double worst_t = 0, worst_l = 0;
    std::size_t worst_i = 0, band = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      SCOPED_TRACE(set.name + " " + render::to_string(method) + ": " + what[i]);
      const render::SkyResult& r = run.results[i];
      const runtime_cpp::SampledSky& c = want[i];
      for (int ch = 0; ch < 3; ++ch) {
        ASSERT_TRUE(std::isfinite(r.transmittance[ch]) && std::isfinite(r.radiance[ch]) &&
                    std::isfinite(r.rayleigh[ch]) && std::isfinite(r.mie[ch]));
        EXPECT_GE(r.transmittance[ch], 0.0f);
        EXPECT_LE(r.transmittance[ch], 1.0f);
        EXPECT_GE(r.radiance[ch], 0.0f);
        EXPECT_GE(r.rayleigh[ch], 0.0f);
        EXPECT_GE(r.mie[ch], 0.0f);
        checks += 5;
        if (c.misses_atmosphere) {
          EXPECT_EQ(r.transmittance[ch], 1.0f);
          EXPECT_EQ(r.radiance[ch], 0.0f);
        }
      }
      // Same tables, same float inputs, the same shared math: the ground decision agrees except
      // where it is a matter of rounding (the GPU's and the CPU's last bits may differ in the
      // entry point from space); there the two results are different rays and not compared.
      const float h_in = std::max(queries[i].altitude_m, 0.0f);
      if (r.hits_ground != c.hits_ground) {
        const bool outside = queries[i].altitude_m > float(a.thickness_m());
        EXPECT_TRUE(outside || decision_in_rounding_band(a, h_in, queries[i].mu)) << "ground flags differ";
        ++band;
        continue;
      }
      // Per-ray bound of tests/test_runtime_vulkan.cpp (derived there from lavapipe's exp and pow
      // ulp errors): 1e-4 relative; floors 1e-30 for transmittance (denormals flushed on the
      // GPU) and 1e-4 x this atmosphere's noon zenith radiance (1e-30 if that is 0).
      double t = 0, l = 0;
      for (int ch = 0; ch < 3; ++ch) {
        const double floor_l = std::max(1e-4 * noon.radiance[ch], 1e-30);
        t = std::max(t, rel(r.transmittance[ch], c.transmittance[ch], 1e-30));
        l = std::max({l, rel(r.radiance[ch], c.radiance[ch], floor_l), rel(r.rayleigh[ch], c.rayleigh[ch], floor_l),
                      rel(r.mie[ch], c.mie[ch], floor_l)});
      }
      if (l > worst_l) worst_i = i;
      worst_t = std::max(worst_t, t);
      worst_l = std::max(worst_l, l);
      EXPECT_LT(t, 1e-4);
      // Where the twilight march runs (its weight > 0) the radiance is a sum of 32 exponentials
      // of optical-depth differences, each float rounding of an optical depth tau becoming a
      // relative error of about tau x 2^-24 on either side: measured max 2.0e-3 on coefficients
      // x1000 (optical depths ~1e3), 1e-4 elsewhere; bound 4e-3 there (also where the two may
      // choose the method apart, below).
      namespace sm = skylut::shared_math::f32;
      const float R = float(a.bottom_radius_m), H = float(a.thickness_m());
      bool marched = false;
      // The ray as the sampler sees it: from a camera above the top, at its entry point.
      const float entry_m = sm::skylut_entry_distance(R, H, h_in, queries[i].mu);
      const float mu_s = entry_m >= 0.0f ? sm::skylut_entry_mu_s(R, h_in, queries[i].mu, queries[i].mu_s,
                                                                 queries[i].nu, entry_m)
                                         : queries[i].mu_s;
      if (entry_m >= 0.0f && !sm::skylut_lit_march_needless(R, H, mu_s)) {
        const float nu = queries[i].nu;
        const float mu = sm::skylut_entry_mu(R, h_in, queries[i].mu, entry_m);
        const float h = sm::skylut_entry_altitude(H, h_in);
        const float d = sm::skylut_distance_to_end(R, H, h, mu, c.hits_ground);
        marched = sm::skylut_lit_march_weight(R, h, mu, mu_s, nu, d, c.hits_ground) > 0.0f;
        // A ray whose shadow interval ends within rounding of its ends: the GPU and the CPU may
        // decide the crossing (march or tables) apart, and then differ by the tables' error.
        const float lo = sm::skylut_shadow_bound(R, h, mu, mu_s, nu, false);
        const float hi = sm::skylut_shadow_bound(R, h, mu, mu_s, nu, true);
        marched = marched || (hi > lo && (std::abs(lo - d) <= 1e-3f * d || std::abs(hi) <= 1e-3f * d));
      }
      EXPECT_LT(l, marched ? 4e-3 : 1e-4) << what[i] << " h " << h_in << " mu " << queries[i].mu << " mu_s " << queries[i].mu_s;
      checks += 2;
    }
    std::printf("%s %s: %zu queries; vs CPU sampler: transmittance max %.2e, radiance max %.2e (%s); %zu ground "
                "decisions inside the rounding band\n",
                set.name.c_str(), render::to_string(method), queries.size(), worst_t, worst_l, what[worst_i].c_str(), band);
  }

  // Aerial perspective: for every camera in the shell (the runtime's aerial perspective is for
  // cameras in it), the points t_k = k/8 of its ray: T in [0, 1], radiance >= 0, finite, and T
  // non-increasing in t up to the table's own interpolation error at the two points (the CPU
  // sampler test's slack, from the same table: along_ray_slack, stress_tables.hpp) and the
  // per-ray GPU/CPU bound of 1e-4 relative on each of the two values.
  std::vector<render::SkyQuery> ap;
  std::vector<AlongRay> along;
  for (const Case& c : grid) {
    const reference::Geometry& g = c.geometry;
    if (g.altitude_m > a.thickness_m()) continue;
    const FloatRay ray = float_ray(a, g.altitude_m, g.view_zenith_deg);
    along.push_back(optical_depth_along(cpu, *b.transmittance, a, ray));
    for (int k = 1; k <= 8; ++k) ap.push_back(query_of(g, ray.length * float(k) / 8.0f));
  }
  const auto run = sky.evaluate(ap, {.method = Method::lut});
  double worst_rise = 0;
  for (std::size_t i = 0; i < ap.size(); i += 8) {
    const AlongRay& ar = along[i / 8];
    for (std::size_t k = 0; k < 8; ++k) {
      const render::SkyResult& r = run.results[i + k];
      for (int ch = 0; ch < 3; ++ch) {
        ASSERT_TRUE(std::isfinite(r.transmittance[ch]) && std::isfinite(r.radiance[ch])) << i;
        EXPECT_GE(r.transmittance[ch], 0.0f);
        EXPECT_LE(r.transmittance[ch], 1.0f);
        EXPECT_GE(r.radiance[ch], 0.0f);
        checks += 3;
        if (k == 0) continue;
        const double prev = run.results[i + k - 1].transmittance[ch];
        const double allowed = prev * std::exp(along_ray_slack(ar, int(k), ch)) * (1 + 2e-4) + 1e-30;
        worst_rise = std::max(worst_rise, (r.transmittance[ch] - prev) / std::max(allowed - prev, 1e-30));
        EXPECT_LE(r.transmittance[ch], allowed) << "query " << i + k << " channel " << ch;
        ++checks;
      }
    }
  }
  // The ray-march (no tables) at the same extremes: finite, in range (Smutny 2021's 16 x 8 steps).
  const auto march = sky.evaluate(queries, {.method = Method::raymarch});
  for (std::size_t i = 0; i < queries.size(); ++i)
    for (int ch = 0; ch < 3; ++ch) {
      const render::SkyResult& r = march.results[i];
      ASSERT_TRUE(std::isfinite(r.transmittance[ch]) && std::isfinite(r.radiance[ch])) << what[i];
      EXPECT_GE(r.transmittance[ch], 0.0f) << what[i];
      EXPECT_LE(r.transmittance[ch], 1.0f) << what[i];
      EXPECT_GE(r.radiance[ch], 0.0f) << what[i];
      checks += 3;
    }
  std::printf("%s: aerial perspective %zu queries (worst transmittance rise / slack %.3f); ray-march %zu queries; "
              "%zu checks in all\n",
              set.name.c_str(), ap.size(), worst_rise, queries.size(), checks);
}

INSTANTIATE_TEST_SUITE_P(Sets, StressRuntime, ::testing::ValuesIn(parameter_set_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
