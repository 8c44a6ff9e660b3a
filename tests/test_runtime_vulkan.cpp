// The GLSL runtime (runtime_glsl/) on Vulkan — lavapipe here, any Vulkan 1.1 device — against
// the C++ CPU sampler, which implements docs/lut_format.md independently in C++ float32, and
// against the double reference. The default `earth` tables are baked in-process on OpenCL.
// Skips where no Vulkan device or no OpenCL device exists.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/geometry_set.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
using render::Method;

struct Fixture {
  atmosphere::Atmosphere atmosphere;
  generator::BakedTables baked;
  std::vector<reference::Geometry> set;
  std::vector<render::SkyQuery> queries;
  std::vector<reference::SkySample> reference;
  reference::SkySample noon;
  std::optional<vulkan::ComputeContext> context;
  std::string skip;
};

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// The cosines exactly as CpuSampler::sample computes them (double, then rounded to float),
// so both samplers see identical inputs.
render::SkyQuery query_of(const reference::Geometry& g) {
  const double vz = radians(g.view_zenith_deg), sz = radians(g.sun_zenith_deg), az = radians(g.azimuth_deg);
  return {static_cast<float>(g.altitude_m), static_cast<float>(std::cos(vz)), static_cast<float>(std::cos(sz)),
          static_cast<float>(std::clamp(std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az), -1.0, 1.0)),
          render::kWholeRay};
}

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    try {
      x.context.emplace(vulkan::ComputeContext::create());
    } catch (const vulkan::VulkanUnavailable& e) {
      x.skip = std::string("no Vulkan device: ") + e.what();
      return x;
    }
    x.atmosphere = atmosphere::preset_atmosphere("earth");
    try {
      x.baked = generator::OpenClGenerator().bake(x.atmosphere, generator::BakeOptions{});
    } catch (const generator::GeneratorError& e) {
      x.skip = std::string("no OpenCL device to bake the tables: ") + e.what();
      return x;
    }
    x.set = reference::accuracy_geometry_set(x.atmosphere.bottom_radius_m, x.atmosphere.thickness_m(), 10000);
    for (const auto& g : x.set) x.queries.push_back(query_of(g));
    // Tolerance 1e-6: its error estimate is far below every table error compared here.
    const reference::ReferenceIntegrator ref(x.atmosphere, reference::ReferenceOptions{1e-6});
    x.reference = reference::evaluate_batch(ref, x.set);
    x.noon = ref.evaluate(reference::Geometry{0, 0, 0, 0});
    return x;
  }();
  return f;
}

#define SKIP_IF_UNAVAILABLE()                        \
  if (!fixture().skip.empty()) GTEST_SKIP() << fixture().skip;

render::GpuSky gpu_sky() {
  Fixture& f = fixture();
  return render::GpuSky(*f.context, runtime_cpp::make_engine_tables(f.atmosphere, f.baked.transmittance, f.baked.scattering));
}

double rel(double got, double want, double floor) {
  return std::abs(got - want) / std::max(std::abs(want), floor);
}

struct Stats {
  double median = 0, p99 = 0, max = 0;
  std::size_t worst = 0;
};
Stats stats(std::vector<double> e) {
  Stats s;
  if (e.empty()) return s;
  s.worst = static_cast<std::size_t>(std::max_element(e.begin(), e.end()) - e.begin());
  s.max = e[s.worst];
  std::sort(e.begin(), e.end());
  s.median = e[e.size() / 2];
  s.p99 = e[std::min(e.size() - 1, static_cast<std::size_t>(0.99 * double(e.size())))];
  return s;
}

// Errors of (transmittance, radiance) results against the reference: transmittance of all
// geometries, radiance with the sun up, radiance of all suns with the 1e-4 x noon floor
// (the three statistics of docs/accuracy.md).
struct Accuracy {
  Stats transmittance, day, all;
};
template <class GetT, class GetL>
Accuracy accuracy(std::size_t n, GetT get_t, GetL get_l) {
  const Fixture& f = fixture();
  std::vector<double> et, ed, ea;
  for (std::size_t i = 0; i < n; ++i) {
    const reference::SkySample& r = f.reference[i];
    double t = 0, d = 0, a = 0;
    for (int c = 0; c < 3; ++c) {
      t = std::max(t, rel(get_t(i, c), r.transmittance[c], 0.0));
      d = std::max(d, rel(get_l(i, c), r.radiance[c], 0.0));
      a = std::max(a, rel(get_l(i, c), r.radiance[c], 1e-4 * f.noon.radiance[c]));
    }
    et.push_back(t);
    if (f.set[i].sun_zenith_deg <= 90.0 && r.radiance[0] > 0) ed.push_back(d);
    ea.push_back(a);
  }
  return {stats(et), stats(ed), stats(ea)};
}

void print(const char* name, const Accuracy& a) {
  std::printf("%-34s T median %.2e p99 %.2e max %.2e | L(sun up) median %.3f%% p99 %.3f%% | "
              "L(all, floor) p99 %.2f%%\n",
              name, a.transmittance.median, a.transmittance.p99, a.transmittance.max, 100 * a.day.median,
              100 * a.day.p99, 100 * a.all.p99);
}

// GPU vs CPU sampler on identical inputs, for one method. The CPU sampler computes distances
// to the ground from the compensated discriminant, so the shader is compiled with
// SKYLUT_COMPENSATED_GROUND (which also checks that `precise` keeps lavapipe from undoing the
// error-free transformations); `plain`: without it, as an engine's default include.
void expect_matches_cpu_sampler(Method method, bool plain = false, const generator::BakedTables* baked = nullptr) {
  Fixture& f = fixture();
  const generator::BakedTables& tables = baked ? *baked : f.baked;
  render::GpuSky sky(*f.context, runtime_cpp::make_engine_tables(f.atmosphere, tables.transmittance, tables.scattering));
  const auto run = sky.evaluate(f.queries, {.method = method, .compensated_ground = !plain});
  const runtime_cpp::CpuSampler cpu(f.atmosphere, tables.transmittance, tables.scattering);
  std::vector<double> dt, dl;
  std::size_t flag_mismatch = 0;
  for (std::size_t i = 0; i < f.set.size(); ++i) {
    const auto& g = f.set[i];
    const runtime_cpp::SampledSky c = cpu.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    const render::SkyResult& r = run.results[i];
    if (c.hits_ground != r.hits_ground) ++flag_mismatch;
    double t = 0, l = 0;
    for (int ch = 0; ch < 3; ++ch) {
      // Floors: lavapipe flushes denormals (exp(-tau) is 0 beyond tau ~ 87 where the CPU keeps
      // a denormal), so transmittance counts absolutely below 1e-30; radiance below
      // 1e-4 x noon, the floor of the accuracy statistics.
      t = std::max(t, rel(r.transmittance[ch], c.transmittance[ch], 1e-30));
      l = std::max({l, rel(r.rayleigh[ch], c.rayleigh[ch], 1e-4 * f.noon.radiance[ch]),
                    rel(r.mie[ch], c.mie[ch], 1e-4 * f.noon.radiance[ch]),
                    rel(r.radiance[ch], c.radiance[ch], 1e-4 * f.noon.radiance[ch])});
    }
    dt.push_back(t);
    dl.push_back(l);
  }
  const Stats st = stats(dt), sl = stats(dl);
  std::printf("%s vs CPU sampler (%s): transmittance rel diff median %.2e p99 %.2e max %.2e; "
              "radiance median %.2e p99 %.2e max %.2e (geometry %zu); ground-flag mismatches %zu\n",
              render::to_string(method), f.context->device_name().c_str(), st.median, st.p99, st.max,
              sl.median, sl.p99, sl.max, sl.worst, flag_mismatch);
  // The ground flag is computed by the same shared-math function with `precise` (no
  // contraction) on both sides: it must agree exactly.
  EXPECT_EQ(flag_mismatch, 0u);
  // Tolerance: lavapipe's exp is off by up to 132 ulp and pow by 18 ulp (measured):
  // 132 * 2^-23 = 1.6e-5 on each exp, and pow in the sun-axis warp moves the texture
  // coordinate by ~18 ulp, which the log-encoded texels turn into ~1e-5 more where they
  // change fastest; two exps in a row (decode, then transmittance in the shadow-exit case)
  // bound a ray by ~1e-4. The transmittance lookup is a cubic from 16 texelFetch texels
  // (docs/lut_format.md "Transmittance filtering") with polynomial weights, no exp or pow,
  // computed in the same order on both sides: it adds only float rounding (a few ulp of tau,
  // ~1e-6 of T at tau ~ 20), so the derivation stands. Measured on lavapipe (printed line,
  // table mapping 2, cubic transmittance): p99 4.7e-6, max 5.1e-5 for radiance, p99 6.9e-7,
  // max 1.0e-6 for transmittance (bilinear hardware filtering: max 2.9e-6). Bounds: max 1e-4
  // (the derived per-ray bound), p99 2e-5 (4x the measured radiance).
  // On the default tables (40 x 112 x 40 x 10): max 1.1e-5. Before the sun coordinate kept a
  // margin from its slice's edges (skylut_scattering_u), a ground ray from 1.37 km with the sun
  // 0.09 deg from the zenith read 1.0e-4 here: the two samplers' last-bit rounding of the packed
  // coordinate mixed different shares of the next slice's horizon texel into it.
  EXPECT_LT(st.p99, 2e-5);
  EXPECT_LT(sl.p99, 2e-5);
  EXPECT_LT(sl.max, 1e-4);
  // The plain ground distance differs from the compensated one only on rays within a few
  // tenths of a degree of the horizon, by the float32 discriminant's rounding 6u (b^2 + c):
  // at the set's worst ray (16.3 km, 4e-6 deg below the horizon) that moves the ground point
  // 15 m and T by ~5e-4 (docs/accuracy.md). Bound 2e-3 (4x) for the plain shader, 1e-4 (the
  // derived per-ray bound) for the compensated one.
  EXPECT_LT(st.max, plain ? 2e-3 : 1e-4);
}

TEST(RuntimeVulkan, TablesMatchCpuSampler) {
  SKIP_IF_UNAVAILABLE();
  expect_matches_cpu_sampler(Method::lut);
}

TEST(RuntimeVulkan, PlainGroundDistanceDiffersFromCpuSamplerOnlyAtGrazingRays) {
  SKIP_IF_UNAVAILABLE();
  expect_matches_cpu_sampler(Method::lut, true);
}

TEST(RuntimeVulkan, ManualFilteringMatchesCpuSampler) {
  SKIP_IF_UNAVAILABLE();
  expect_matches_cpu_sampler(Method::lut_manual);
}

// Tables with the multiple component (docs/lut_format.md "Multiple scattering"): the runtime
// samples it from the Rayleigh texture's second block of slices and adds it without a phase,
// at the camera; the CPU sampler reads its own channels. The same bounds: one more decode
// (one exp) per ray, no other arithmetic. The component is a large part of the sky here (its
// share printed), so the comparison covers it.
TEST(RuntimeVulkan, MultipleScatteringTablesMatchCpuSampler) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::approx;
  const generator::BakedTables approx = generator::OpenClGenerator().bake(f.atmosphere, o);
  const runtime_cpp::EngineTables t = runtime_cpp::make_engine_tables(f.atmosphere, approx.transmittance, approx.scattering);
  ASSERT_TRUE(t.scattering_rayleigh);
  EXPECT_EQ(t.scattering_rayleigh->depth, 2 * approx.scattering->meta.size_r);
  EXPECT_EQ(t.scattering_mie->depth, approx.scattering->meta.size_r);
  EXPECT_EQ(t.params.scattering_has_multiple, 1.0f);
  const runtime_cpp::CpuSampler cpu(f.atmosphere, approx.transmittance, approx.scattering);
  std::vector<double> share;
  for (const auto& g : f.set) {
    const auto c = cpu.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    if (c.radiance[1] > 0) share.push_back(c.multiple[1] / c.radiance[1]);
  }
  std::sort(share.begin(), share.end());
  std::printf("multiple scattering: median share %.3f of the green radiance over %zu rays\n",
              share[share.size() / 2], share.size());
  EXPECT_GT(share[share.size() / 2], 0.05);
  expect_matches_cpu_sampler(Method::lut, false, &approx);
  expect_matches_cpu_sampler(Method::lut_manual, false, &approx);
}

// Accuracy against the reference: the GPU's figures must be the CPU sampler's (both are the
// same tables sampled the same way), and the 8-bit-weight emulation shows what a real GPU's
// hardware filtering adds (reported; the manual mode avoids it).
TEST(RuntimeVulkan, AccuracyAgainstReference) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  auto sky = gpu_sky();
  const auto hw = sky.evaluate(f.queries, {.method = Method::lut});
  const auto manual = sky.evaluate(f.queries, {.method = Method::lut_manual});
  const auto n = f.set.size();
  auto cpu_stats = [&](runtime_cpp::Filtering filtering) {
    const runtime_cpp::CpuSampler cpu(f.atmosphere, f.baked.transmittance, f.baked.scattering, filtering);
    std::vector<runtime_cpp::SampledSky> s;
    for (const auto& g : f.set) s.push_back(cpu.sample(g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg));
    return accuracy(n, [&](std::size_t i, int c) { return s[i].transmittance[c]; },
                    [&](std::size_t i, int c) { return s[i].radiance[c]; });
  };
  const Accuracy a_hw = accuracy(n, [&](std::size_t i, int c) { return hw.results[i].transmittance[c]; },
                                 [&](std::size_t i, int c) { return hw.results[i].radiance[c]; });
  const Accuracy a_manual = accuracy(n, [&](std::size_t i, int c) { return manual.results[i].transmittance[c]; },
                                     [&](std::size_t i, int c) { return manual.results[i].radiance[c]; });
  const Accuracy a_cpu = cpu_stats(runtime_cpp::Filtering::exact);
  const Accuracy a_8bit = cpu_stats(runtime_cpp::Filtering::gpu_8bit_weights);
  print("GPU, hardware filtering", a_hw);
  print("GPU, manual filtering", a_manual);
  print("CPU sampler, exact weights", a_cpu);
  print("CPU sampler, 8-bit weights", a_8bit);
  // Same tables, same sampling: statistics within 2 % of each other (the per-ray differences
  // are <= 1e-4 relative, test above; a p99 moves by less than that in relative terms unless
  // rays sit exactly at the percentile, hence a 2 % margin). Transmittance: with the cubic
  // filter its p99 error is ~2e-5, so the per-ray GPU-CPU difference itself (max 1.0e-6
  // measured, test above) is 5 % of it; a quantile moves by at most the largest per-ray
  // difference, so the bound is 2 % plus 2e-6 (2x that difference). Measured: p99 2.07e-5
  // (GPU) against 2.10e-5 (CPU).
  for (const Accuracy* a : {&a_hw, &a_manual}) {
    EXPECT_NEAR(a->day.median, a_cpu.day.median, 0.02 * a_cpu.day.median);
    EXPECT_NEAR(a->day.p99, a_cpu.day.p99, 0.02 * a_cpu.day.p99);
    EXPECT_NEAR(a->transmittance.p99, a_cpu.transmittance.p99, 0.02 * a_cpu.transmittance.p99 + 2e-6);
  }
  // The transmittance target's remaining gap (docs/accuracy.md): the cubic filter brings the
  // p99 to ~2e-5; the maximum (8.7e-4) is a ground ray grazing the ground within 1e-5 deg of
  // the horizon, limited by float32 inputs. Guard the filter's gain: p99 <= 5e-5 (bilinear:
  // 9.7e-4).
  EXPECT_LE(a_hw.transmittance.p99, 5e-5);
  EXPECT_LE(a_cpu.transmittance.p99, 5e-5);
  // The tables' sun-up targets (docs/accuracy.md) hold on the GPU too.
  EXPECT_LE(a_hw.day.median, 0.002);
  EXPECT_LE(a_hw.day.p99, 0.01);
}

// The ray-march in GLSL converges to the reference: Smutny 2021's 16 x 8 and finer settings.
TEST(RuntimeVulkan, RaymarchConvergesToReference) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  auto sky = gpu_sky();
  const std::size_t n = 2000;  // the ray-march is slow on lavapipe; the first 2,000 of the set
  std::vector<render::SkyQuery> q(f.queries.begin(), f.queries.begin() + n);
  double previous_p99 = 1e30;
  for (auto [view, light] : {std::pair{16, 8}, std::pair{64, 16}, std::pair{256, 64}}) {
    const auto run = sky.evaluate(q, {.method = Method::raymarch, .view_steps = view, .light_steps = light});
    const Accuracy a = accuracy(n, [&](std::size_t i, int c) { return run.results[i].transmittance[c]; },
                                [&](std::size_t i, int c) { return run.results[i].radiance[c]; });
    char name[64];
    std::snprintf(name, sizeof name, "ray-march %d x %d", view, light);
    print(name, a);
    EXPECT_LT(a.day.p99, previous_p99) << name;  // more steps, smaller error
    previous_p99 = a.day.p99;
  }
  // Converged: the midpoint rule's O(N^-2) on smooth rays, limited by the shadow edge's O(1/N);
  // measured p99 at 256 x 64 printed above; 2 % leaves a margin above it.
  EXPECT_LT(previous_p99, 0.02);
}

// Aerial perspective with the multiple component (skylut_radiance_to_point): the tables with it
// minus the same single-scattering tables without it (bit for bit the same Rayleigh and Mie
// values) is E max(M(camera) - T(camera, point) M(point), 0), M from the CPU sampler at the
// camera and at the point (shared-math geometry, as the runtime computes it) and T from the GPU.
// Bound: the difference of two float sums of magnitude L against M ~ 0.25 L, so float rounding
// (1e-6 L) and lavapipe's exp (1.6e-5 per decode, three decodes) give ~5e-5 of L; bound 2e-4 of
// the total radiance (4x; measured on lavapipe: 5.2e-6).
TEST(RuntimeVulkan, AerialPerspectiveAddsTheMultipleComponent) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  namespace sm = shared_math::f32;
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::approx;
  const generator::BakedTables approx = generator::OpenClGenerator().bake(f.atmosphere, o);
  const lut_formats::Table rayleigh = lut_formats::scattering_part(*approx.scattering, lut_formats::ScatteringComponent::rayleigh);
  const lut_formats::Table mie = lut_formats::scattering_part(*approx.scattering, lut_formats::ScatteringComponent::mie);
  const std::optional<lut_formats::Table> single = lut_formats::merge_scattering_parts(&rayleigh, &mie, nullptr, "single");
  render::GpuSky with(*f.context, runtime_cpp::make_engine_tables(f.atmosphere, approx.transmittance, approx.scattering));
  render::GpuSky without(*f.context, runtime_cpp::make_engine_tables(f.atmosphere, approx.transmittance, single));
  const runtime_cpp::CpuSampler cpu(f.atmosphere, approx.transmittance, approx.scattering);
  const float R = float(f.atmosphere.bottom_radius_m), H = float(f.atmosphere.thickness_m());
  std::vector<render::SkyQuery> q;
  for (std::size_t i = 0; i < f.queries.size() && q.size() < 300; ++i) {
    render::SkyQuery x = f.queries[i];
    if (x.altitude_m > 20000.0f) continue;  // cameras inside the atmosphere: no entry step
    const bool ground = sm::skylut_ray_hits_ground(R, x.altitude_m, x.mu);
    x.distance_m = 0.5f * sm::skylut_distance_to_end(R, H, x.altitude_m, x.mu, ground);
    q.push_back(x);
  }
  const auto a = with.evaluate(q, {.method = Method::lut}), b = without.evaluate(q, {.method = Method::lut});
  std::size_t checked = 0, over = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const render::SkyQuery& x = q[i];
    const bool ground = sm::skylut_ray_hits_ground(R, x.altitude_m, x.mu);
    const float t = x.distance_m;
    const float h_t = std::clamp(sm::skylut_altitude_along_ray(R, x.altitude_m, x.mu, t), 0.0f, H);
    const float mu_t = sm::skylut_zenith_cosine_at_distance(R, x.altitude_m, x.mu, x.mu, 1.0f, t);
    const float mu_s_t = sm::skylut_zenith_cosine_at_distance(R, x.altitude_m, x.mu, x.mu_s, x.nu, t);
    const auto m0 = cpu.multiple_scattering(x.altitude_m, x.mu, x.mu_s, x.nu, ground);
    const auto m1 = cpu.multiple_scattering(h_t, mu_t, mu_s_t, x.nu, ground);
    for (int c = 0; c < 3; ++c) {
      const double want = f.atmosphere.solar_irradiance[c] *
                          std::max(double(m0[c]) - double(a.results[i].transmittance[c]) * double(m1[c]), 0.0);
      const double got = double(a.results[i].radiance[c]) - double(b.results[i].radiance[c]);
      const double e = std::abs(got - want) / std::max(double(a.results[i].radiance[c]), 1e-30);
      worst = std::max(worst, e);
      over += e > 2e-4 ? 1 : 0;
    }
    checked += m0[0] > 0.0f && m0[1] > 0.0f && m0[2] > 0.0f ? 1 : 0;
  }
  std::printf("aerial perspective with multiple scattering, %zu segments: largest difference %.3g of the radiance\n",
              q.size(), worst);
  EXPECT_GT(checked, q.size() / 2);
  EXPECT_EQ(over, 0u);
}

// Aerial perspective: S(camera -> point) and T(camera, point) against the reference by the
// additivity of single scattering, S(c->p) = S(c->end) - T(c, p) S(p->end), every term in
// double; also the limits distance -> 0 (nothing) and distance -> ray length (the sky).
TEST(RuntimeVulkan, AerialPerspectiveAgainstReference) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  auto sky = gpu_sky();
  const reference::ReferenceIntegrator ref(f.atmosphere, reference::ReferenceOptions{1e-6});
  const double R = f.atmosphere.bottom_radius_m;
  std::vector<render::SkyQuery> q;
  std::vector<reference::Geometry> cam, point;
  std::vector<double> dist;
  // Ground-level cameras with the sun up, looking over the ground at 1-50 km: the scenes
  // aerial perspective is for (sky rays that do not graze the horizon).
  for (std::size_t i = 0; i < f.set.size() && q.size() < 300; ++i) {
    const reference::Geometry& g = f.set[i];
    if (g.altitude_m > 2000 || g.sun_zenith_deg > 80 || g.view_zenith_deg < 30 || g.view_zenith_deg > 88) continue;
    const double t = 1000.0 + 49000.0 * double(q.size() % 50) / 49.0;
    const double mu = std::cos(radians(g.view_zenith_deg)), r = R + g.altitude_m;
    const double r_p = std::sqrt(r * r + t * (2 * r * mu + t));
    const double mu_p = (r * mu + t) / r_p;
    const double mu_s = std::cos(radians(g.sun_zenith_deg)), nu = reference::view_sun_cosine(g);
    const double mu_s_p = (r * mu_s + t * nu) / r_p;
    // The point's geometry: same nu; its azimuth from the spherical law of cosines.
    const double vz_p = std::acos(std::clamp(mu_p, -1.0, 1.0)), sz_p = std::acos(std::clamp(mu_s_p, -1.0, 1.0));
    const double cos_az = (nu - mu_p * mu_s_p) / std::max(std::sin(vz_p) * std::sin(sz_p), 1e-12);
    reference::Geometry p{r_p - R, vz_p * 180 / std::numbers::pi, sz_p * 180 / std::numbers::pi,
               std::acos(std::clamp(cos_az, -1.0, 1.0)) * 180 / std::numbers::pi};
    cam.push_back(g);
    point.push_back(p);
    dist.push_back(t);
    render::SkyQuery sq = query_of(g);
    sq.distance_m = static_cast<float>(t);
    q.push_back(sq);
  }
  ASSERT_GE(q.size(), 100u);
  const auto run = sky.evaluate(q, {.method = Method::lut});
  std::vector<double> et, el;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const reference::SkySample a = ref.evaluate(cam[i]), b = ref.evaluate(point[i]);
    const atmosphere::Rgb t = ref.transmittance(cam[i].altitude_m, std::cos(radians(cam[i].view_zenith_deg)), dist[i]);
    double e_t = 0, e_l = 0;
    for (int c = 0; c < 3; ++c) {
      const double want = a.radiance[c] - t[c] * b.radiance[c];
      e_t = std::max(e_t, rel(run.results[i].transmittance[c], t[c], 0.0));
      e_l = std::max(e_l, rel(run.results[i].radiance[c], want, 1e-4 * f.noon.radiance[c]));
    }
    et.push_back(e_t);
    el.push_back(e_l);
  }
  const Stats st = stats(et), sl = stats(el);
  std::printf("aerial perspective, %zu rays of 1-50 km: T median %.2e max %.2e | L median %.3f%% p99 %.3f%% max %.3f%%\n",
              q.size(), st.median, st.max, 100 * sl.median, 100 * sl.p99, 100 * sl.max);
  // The difference of two table values, each within the tables' sun-up error (p99 1 %),
  // relative to a smaller result: measured above; bounds 2x the measured values, rounded up.
  // Transmittance (cubic filter): measured median 1.8e-7, max 4.3e-6 (bilinear: 6.3e-5,
  // 3.8e-4); bound 1e-4, well under bilinear's maximum.
  EXPECT_LT(st.max, 1e-4);
  EXPECT_LT(sl.median, 0.01);
  EXPECT_LT(sl.p99, 0.1);

  // Limits: distance 0 sees nothing; beyond the end of the ray it is the sky.
  std::vector<render::SkyQuery> limits;
  for (std::size_t i = 0; i < 50; ++i) {
    render::SkyQuery a = q[i], b = q[i];
    a.distance_m = 0.0f;
    b.distance_m = 1e9f;
    limits.push_back(a);
    limits.push_back(b);
    limits.push_back(q[i]);
    limits.back().distance_m = render::kWholeRay;
  }
  const auto lim = sky.evaluate(limits, {.method = Method::lut});
  for (std::size_t i = 0; i < 50; ++i) {
    const auto& zero = lim.results[3 * i];
    const auto& far = lim.results[3 * i + 1];
    const auto& whole = lim.results[3 * i + 2];
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(zero.radiance[c], 0.0f);
      EXPECT_EQ(zero.transmittance[c], 1.0f);
      // The point at the end of the ray looks up tau and S at the ray's end (0 up to float
      // rounding of the end point): within 1e-4 of the sky value.
      EXPECT_NEAR(far.radiance[c], whole.radiance[c], 1e-4 * whole.radiance[c] + 1e-12);
      EXPECT_NEAR(far.transmittance[c], whole.transmittance[c], 1e-4);
    }
  }
}

// Cameras in space: a ray that misses the atmosphere sees nothing with transmittance 1; one
// that enters sees what a camera at the entry point sees.
TEST(RuntimeVulkan, CameraInSpace) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  auto sky = gpu_sky();
  const double R = f.atmosphere.bottom_radius_m, H = f.atmosphere.thickness_m();
  const double h = 10 * R;  // 10 planet radii away
  const double r = R + h;
  const double mu_edge = -std::sqrt(1 - std::pow((R + H) / r, 2));  // grazes the top sphere
  std::vector<render::SkyQuery> q = {
      {float(h), 1.0f, 0.5f, 0.5f, render::kWholeRay},                       // away from the planet
      {float(h), float(mu_edge + 1e-3), 0.5f, 0.0f, render::kWholeRay},      // misses, just outside
      {float(h), -1.0f, 0.5f, -0.5f, render::kWholeRay},                     // straight down
      {float(H), -1.0f, 0.5f, -0.5f, render::kWholeRay},                     // the same ray at the top
  };
  const auto run = sky.evaluate(q, {.method = Method::lut});
  for (int k = 0; k < 2; ++k)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(run.results[k].radiance[c], 0.0f) << k;
      EXPECT_EQ(run.results[k].transmittance[c], 1.0f) << k;
    }
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(run.results[2].radiance[c], 0.0f);
    // The entry point is computed in float from 10 radii away (~0.5 m of 7e7 m per ulp):
    // the same texel coordinates to ~1e-6.
    EXPECT_NEAR(run.results[2].radiance[c], run.results[3].radiance[c], 1e-4 * run.results[3].radiance[c]);
    EXPECT_NEAR(run.results[2].transmittance[c], run.results[3].transmittance[c], 1e-4);
  }
}

}  // namespace

namespace {

// skylut_sky_irradiance_node and skylut_sun_irradiance_on (runtime_glsl/skylut_irradiance.glsl)
// against CpuSampler::sky_irradiance / sun_irradiance on the same tables: one invocation per
// node slot, summed here (the parallel form; the serial skylut_sky_irradiance is checked against
// that sum where lavapipe can run it, below). The same rule and nodes, each node's radiance
// within the per-ray bound above (1e-4); the node directions are computed in float here and in
// double on the CPU. Measured (printed below): 4.6e-4 inside the atmosphere, bound 1e-3 for a
// weighted mean of rays each within the per-ray bound; from space (400 km) a tilted surface's
// hemisphere holds the limb, whose rays enter the atmosphere where float and double part most:
// measured 2.2e-3, bound 5e-3.
TEST(RuntimeVulkan, SkyIrradianceMatchesCpuSampler) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  const runtime_cpp::CpuSampler cpu(f.atmosphere, f.baked.transmittance, f.baked.scattering);
  struct Surface { double h, sz, nz, na; };
  std::vector<Surface> surfaces;
  for (double h : {0.0, 1500.0, 30000.0, 400000.0})
    for (double sz : {0.0, 60.0, 88.0, 93.0})
      for (auto [nz, na] : {std::pair{0.0, 0.0}, {50.0, 30.0}, {90.0, 180.0}, {150.0, 0.0}})
        surfaces.push_back({h, sz, nz, na});
  const int slots = render::irradiance_slots();
  const auto surface_query = [&](const Surface& s, int slot) {
    render::SkyQuery q;
    q.altitude_m = static_cast<float>(s.h);
    q.mu = static_cast<float>(std::cos(radians(s.nz)));
    q.mu_s = static_cast<float>(std::cos(radians(s.sz)));
    q.nu = static_cast<float>(std::cos(radians(s.nz)) * std::cos(radians(s.sz)) +
                              std::sin(radians(s.nz)) * std::sin(radians(s.sz)) * std::cos(radians(s.na)));
    q.distance_m = 0.0f;
    for (int c = 0; c < 3; ++c) q.ground_albedo[c] = static_cast<float>(f.atmosphere.ground_albedo[c]);
    q.irradiance_slot = slot;
    return q;
  };
  std::vector<render::SkyQuery> queries;
  for (const Surface& s : surfaces)
    for (int slot = 0; slot < slots; ++slot) queries.push_back(surface_query(s, slot));
  render::GpuSky sky = gpu_sky();
  const auto run = sky.evaluate(queries, {.method = Method::irradiance, .compensated_ground = true});
  const auto noon = cpu.sky_irradiance(0, 0, 0, 0);
  double worst = 0, worst_space = 0, worst_sun = 0;
  std::vector<std::array<double, 3>> sums(surfaces.size());
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const Surface& s = surfaces[i];
    for (int slot = 0; slot < slots; ++slot)
      for (int c = 0; c < 3; ++c) sums[i][c] += run.results[i * slots + slot].radiance[c];
    const auto want = cpu.sky_irradiance(s.h, s.sz, s.nz, s.na);
    const auto want_sun = cpu.sun_irradiance(s.h, s.sz, s.nz, s.na);
    const auto& got_sun = run.results[i * slots].transmittance;
    for (int c = 0; c < 3; ++c) {
      // Floor 1e-4 of the noon irradiance (the planet's shadow has none to speak of).
      const double e = rel(sums[i][c], want[c], 1e-4 * noon[c]);
      const double e_sun = rel(got_sun[c], want_sun[c], 1e-4 * f.atmosphere.solar_irradiance[c]);
      const bool limb = s.h > f.atmosphere.thickness_m() && s.nz > 0.0;
      EXPECT_LT(e, limb ? 5e-3 : 1e-3) << "h " << s.h << " sun " << s.sz << " normal " << s.nz << "/" << s.na << " channel " << c;
      EXPECT_LT(e_sun, 1e-4) << "h " << s.h << " sun " << s.sz << " normal " << s.nz << "/" << s.na;
      (limb ? worst_space : worst) = std::max(limb ? worst_space : worst, e);
      worst_sun = std::max(worst_sun, e_sun);
    }
  }
  // The serial form, where no view ray needs the twilight march (sun zenith <= 60 deg): its
  // loop passes stay under lavapipe's bound. The same terms summed in another order: float
  // rounding of ~1000 terms, measured 4.7e-6; bound 2e-5.
  std::vector<render::SkyQuery> whole;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    if (surfaces[i].sz <= 60.0) {
      whole.push_back(surface_query(surfaces[i], -1));
      which.push_back(i);
    }
  const auto serial = sky.evaluate(whole, {.method = Method::irradiance, .compensated_ground = true});
  double worst_serial = 0;
  for (std::size_t w = 0; w < whole.size(); ++w)
    for (int c = 0; c < 3; ++c) {
      const double e = rel(serial.results[w].radiance[c], sums[which[w]][c], 1e-4 * noon[c]);
      EXPECT_LT(e, 2e-5) << "serial, surface " << which[w];
      worst_serial = std::max(worst_serial, e);
    }
  std::printf("sky irradiance, GLSL vs CPU sampler, %zu surfaces: max %.2e, tilted in space %.2e (sun %.2e); "
              "serial vs slots %.2e\n", surfaces.size(), worst, worst_space, worst_sun, worst_serial);
}

}  // namespace
