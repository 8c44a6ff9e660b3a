// The aerial-perspective volume (runtime_glsl/skylut_aerial.glsl) on Vulkan (lavapipe here):
// built from the default `earth` tables for a camera and a sun, sampled for points at 100 m to
// 100 km, against the double reference by the additivity of single scattering and against the
// tables' own aerial perspective (skylut_radiance_to_point, the difference of two lookups).
// The mapping pairs run on the CPU (shared math in double and float). Skips without a Vulkan or
// OpenCL device.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/runtime_cpp/aerial.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
using render::Method;

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// --- The mapping, forward and inverse (no device) ---------------------------------------------

TEST(AerialMapping, ViewAxisRoundTripsAndCrowdsAtTheHorizontal) {
  namespace m = shared_math::f64;
  for (double mu = -1.0; mu <= 1.0; mu += 1.0 / 64) EXPECT_NEAR(m::skylut_aerial_mu_from_x(m::skylut_aerial_x_mu(mu)), mu, 1e-15);
  for (double x = 0.0; x <= 1.0; x += 1.0 / 64) EXPECT_NEAR(m::skylut_aerial_x_mu(m::skylut_aerial_mu_from_x(x)), x, 1e-15);
  EXPECT_DOUBLE_EQ(m::skylut_aerial_x_mu(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(m::skylut_aerial_x_mu(0.0), 0.5);
  EXPECT_DOUBLE_EQ(m::skylut_aerial_x_mu(1.0), 1.0);
  // Monotonic, and the first node off the horizontal of a 32-node axis is 0.0042 in mu
  // (0.24 deg): ((2 / 31)^2).
  for (double x = 0.0; x < 1.0; x += 1.0 / 128) EXPECT_LT(m::skylut_aerial_mu_from_x(x), m::skylut_aerial_mu_from_x(x + 1.0 / 128));
  EXPECT_NEAR(m::skylut_aerial_mu_from_x(0.5 + 1.0 / 31.0), 4.0 / 961.0, 1e-15);
  // Float: the round trip to float rounding (one sqrt and one square: a few ulp of x).
  namespace f = shared_math::f32;
  for (float mu = -1.0f; mu <= 1.0f; mu += 1.0f / 64) EXPECT_NEAR(f::skylut_aerial_mu_from_x(f::skylut_aerial_x_mu(mu)), mu, 4e-7f);
}

TEST(AerialMapping, DepthAxisRoundTripsOnGeometricSlices) {
  namespace m = shared_math::f64;
  const double near = 50.0, far = 200000.0;
  for (double s = 0.0; s <= 1.0; s += 1.0 / 31) {
    const double t = m::skylut_aerial_depth_from_unit(s, near, far);
    EXPECT_NEAR(m::skylut_aerial_depth_unit(t, near, far), s, 1e-14);
  }
  EXPECT_DOUBLE_EQ(m::skylut_aerial_depth_from_unit(0.0, near, far), near);
  EXPECT_NEAR(m::skylut_aerial_depth_from_unit(1.0, near, far), far, 1e-9 * far);
  // Each slice the same factor deeper than the one before: (far / near)^(1 / 31).
  const double ratio = std::pow(far / near, 1.0 / 31);
  EXPECT_NEAR(m::skylut_aerial_depth_from_unit(11.0 / 31, near, far) / m::skylut_aerial_depth_from_unit(10.0 / 31, near, far),
              ratio, 1e-12);
  // Clamped outside [near, far].
  EXPECT_EQ(m::skylut_aerial_depth_unit(1.0, near, far), 0.0);
  EXPECT_EQ(m::skylut_aerial_depth_unit(1e7, near, far), 1.0);
}

TEST(AerialMapping, ShapeChecksNameTheField) {
  runtime_cpp::AerialVolumeShape s;
  EXPECT_NO_THROW(runtime_cpp::validate(s));
  s.slices = 1;
  try {
    runtime_cpp::validate(s);
    FAIL() << "slices = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slices = 1; allowed: 2..256"), std::string::npos) << e.what();
  }
  s = {};
  s.near_m = 0.0;
  EXPECT_THROW(runtime_cpp::validate(s), std::invalid_argument);
  s = {};
  s.far_m = s.near_m;
  EXPECT_THROW(runtime_cpp::validate(s), std::invalid_argument);
  // The texture is blocks x size_nu wide: 80 columns fit three blocks in 256 texels, not four.
  s = {};
  s.size_nu = 80;
  EXPECT_NO_THROW(runtime_cpp::validate(s, runtime_cpp::aerial_blocks(false)));
  EXPECT_EQ(s.width(runtime_cpp::aerial_blocks(true)), 320);
  try {
    runtime_cpp::validate(s, runtime_cpp::aerial_blocks(true));
    FAIL() << "size_nu = 80 accepted with 4 blocks";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("size_nu = 80; allowed: 2..64"), std::string::npos) << e.what();
  }
  try {
    runtime_cpp::validate(runtime_cpp::AerialVolumeShape{}, 0);
    FAIL() << "blocks = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("blocks = 0; allowed: 3..4"), std::string::npos) << e.what();
  }
}

// --- On the device ------------------------------------------------------------------------------

struct Fixture {
  atmosphere::Atmosphere atmosphere;
  generator::BakedTables baked;
  std::optional<vulkan::ComputeContext> context;
  std::optional<reference::ReferenceIntegrator> reference;
  atmosphere::Rgb floor{};
  std::string skip;
};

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
    // Tolerance 1e-7 on each whole ray: the segment is their difference, down to 1/1000 of
    // the whole ray on a 100 m segment, so the reference's own error there stays below 1e-4.
    x.reference.emplace(x.atmosphere, reference::ReferenceOptions{1e-7});
    x.floor = accuracy::noon_floor(x.reference->evaluate(reference::Geometry{0, 0, 0, 0}).radiance);
    return x;
  }();
  return f;
}

#define SKIP_IF_UNAVAILABLE() \
  if (!fixture().skip.empty()) GTEST_SKIP() << fixture().skip;

render::GpuSky gpu_sky() {
  Fixture& f = fixture();
  return render::GpuSky(*f.context, runtime_cpp::make_engine_tables(f.atmosphere, f.baked.transmittance, f.baked.scattering));
}

struct Camera {
  const char* name;
  double altitude_m;
  double sun_zenith_deg;
};

// The ground at noon, in the afternoon and at a low sun, a hill and an airliner.
const Camera kCameras[] = {
    {"noon", 2.0, 30.0}, {"afternoon", 2.0, 70.0}, {"low sun", 2.0, 85.0}, {"2km", 2000.0, 60.0}, {"10km", 10000.0, 45.0},
};

// One segment: the camera's ray, the point at distance_m on it, as reference geometries.
struct Segment {
  reference::Geometry camera, point;
  double distance_m;
  render::SkyQuery query;
};

// The point's geometry on the camera's ray (Bruneton 2017, eqs. for r_d, mu_d, mu_s_d); its
// azimuth from the spherical law of cosines with the same nu.
reference::Geometry point_on(const reference::Geometry& g, double R, double t) {
  const double mu = std::cos(radians(g.view_zenith_deg)), r = R + g.altitude_m;
  const double r_p = std::sqrt(r * r + t * (2 * r * mu + t));
  const double mu_p = std::clamp((r * mu + t) / r_p, -1.0, 1.0);
  const double mu_s = std::cos(radians(g.sun_zenith_deg)), nu = reference::view_sun_cosine(g);
  const double mu_s_p = std::clamp((r * mu_s + t * nu) / r_p, -1.0, 1.0);
  const double vz_p = std::acos(mu_p), sz_p = std::acos(mu_s_p);
  const double cos_az = (nu - mu_p * mu_s_p) / std::max(std::sin(vz_p) * std::sin(sz_p), 1e-12);
  return {r_p - R, vz_p * 180 / std::numbers::pi, sz_p * 180 / std::numbers::pi,
          std::acos(std::clamp(cos_az, -1.0, 1.0)) * 180 / std::numbers::pi};
}

// View zeniths 5..175 deg and 1 deg steps around the local horizontal, azimuths 0, 90, 180 deg
// from the sun, distances 100 m .. 100 km by factors of sqrt(10), each shorter than the ray (a
// point on the ground at most).
std::vector<Segment> segments_of(const Camera& c, double R, double H) {
  std::vector<double> zeniths;
  for (double vz = 5.0; vz < 180.0; vz += 10.0) zeniths.push_back(vz);
  for (double vz = 87.0; vz <= 93.0; vz += 1.0) zeniths.push_back(vz);
  std::vector<Segment> out;
  for (double vz : zeniths)
    for (double az : {0.0, 90.0, 180.0}) {
      const reference::Geometry g{c.altitude_m, vz, c.sun_zenith_deg, az};
      const double mu = std::cos(radians(vz)), r = R + c.altitude_m;
      // Ray length: to the ground if it hits it, else to the top (the near roots).
      const double b = r * mu, ground_disc = b * b - c.altitude_m * (2 * R + c.altitude_m);
      const bool ground = mu < 0 && ground_disc >= 0;
      const double top_disc = b * b + (H - c.altitude_m) * (2 * R + H + c.altitude_m);
      const double length = ground ? c.altitude_m * (2 * R + c.altitude_m) / (-b + std::sqrt(ground_disc))
                                   : -b + std::sqrt(top_disc);
      for (double t = 100.0; t <= 100000.0 * 1.001; t *= std::sqrt(10.0)) {
        if (t >= 0.999 * length) continue;
        Segment s{g, point_on(g, R, t), t, {}};
        const double sz = radians(c.sun_zenith_deg);
        s.query = {static_cast<float>(c.altitude_m), static_cast<float>(mu), static_cast<float>(std::cos(sz)),
                   static_cast<float>(reference::view_sun_cosine(g)), static_cast<float>(t)};
        out.push_back(s);
      }
    }
  return out;
}

struct Errors {
  accuracy::ErrorStatistics radiance, transmittance;
};

// Floored relative errors (docs/accuracy.md, floor 1e-4 of the noon zenith) of the segments'
// in-scattered radiance against want = S(c -> end) - T(c, p) S(p -> end), and the relative
// error of T(c, p), every reference term in double.
Errors compare(const render::QueryRun& run, const std::vector<Segment>& set, const std::vector<atmosphere::Rgb>& want_l,
               const std::vector<atmosphere::Rgb>& want_t) {
  accuracy::ErrorAccumulator l, t;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto& r = run.results[i];
    l.add(accuracy::floored_error({r.radiance[0], r.radiance[1], r.radiance[2]}, want_l[i], fixture().floor), set[i].camera, i);
    t.add(accuracy::transmittance_error({r.transmittance[0], r.transmittance[1], r.transmittance[2]}, want_t[i]),
          set[i].camera, i);
  }
  return {l.statistics(), t.statistics()};
}

void print(const char* what, const char* camera, std::size_t n, const Errors& e) {
  std::printf("%-22s %-9s n %4zu | L median %.3f%% p99 %.3f%% max %.3f%% | T max %.2e\n", what, camera, n,
              100 * e.radiance.median, 100 * e.radiance.p99, 100 * e.radiance.max, e.transmittance.max);
}

// The target: p99 <= 1 % on 100 m .. 100 km with the sun up, for each camera, and no worse
// than the tables' difference of two lookups. Measured (default shape 16 x 64 x 32, 4 steps per
// slice, lavapipe): radiance p99 0.38 % (noon) .. 0.64 % (low sun), max 0.80 %; the tables'
// p99 3.0 % .. 98 % on the same segments. The view axis dominates: 32 rows gave p99 0.71 ..
// 1.14 %, while 64 slices, 8 steps per slice or 32 view-sun columns changed it by < 0.1 %.
// docs/glsl_api.md "Aerial-perspective volume" quotes these lines.
TEST(AerialVolume, MeetsTheTargetAgainstTheReference) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  render::GpuSky sky = gpu_sky();
  const double R = f.atmosphere.bottom_radius_m, H = f.atmosphere.thickness_m();
  accuracy::ErrorAccumulator all;
  for (const Camera& c : kCameras) {
    const auto set = segments_of(c, R, H);
    ASSERT_GE(set.size(), 100u) << c.name;
    std::vector<reference::Geometry> geometries;
    for (const auto& s : set) geometries.push_back(s.camera), geometries.push_back(s.point);
    const auto samples = reference::evaluate_batch(*f.reference, geometries);
    std::vector<atmosphere::Rgb> want_l, want_t;
    for (std::size_t i = 0; i < set.size(); ++i) {
      const atmosphere::Rgb t =
          f.reference->transmittance(c.altitude_m, std::cos(radians(set[i].camera.view_zenith_deg)), set[i].distance_m);
      atmosphere::Rgb l{};
      for (int ch = 0; ch < 3; ++ch) l[ch] = samples[2 * i].radiance[ch] - t[ch] * samples[2 * i + 1].radiance[ch];
      want_l.push_back(l);
      want_t.push_back(t);
    }
    std::vector<render::SkyQuery> q;
    for (const auto& s : set) q.push_back(s.query);
    render::QueryOptions o;
    o.method = Method::aerial;
    const render::QueryRun volume = sky.evaluate(q, o);
    EXPECT_TRUE(volume.aerial_built);
    o.method = Method::lut;
    const render::QueryRun tables = sky.evaluate(q, o);
    const Errors ev = compare(volume, set, want_l, want_t), et = compare(tables, set, want_l, want_t);
    print("volume vs reference", c.name, set.size(), ev);
    print("tables vs reference", c.name, set.size(), et);
    EXPECT_EQ(ev.radiance.non_finite, 0u) << c.name;
    EXPECT_LE(ev.radiance.p99, 0.01) << c.name;
    EXPECT_LE(ev.radiance.p99, et.radiance.p99) << c.name;
    // Transmittance (relative): largest on 100 km segments within 2 deg of the horizon, where
    // the view axis interpolates between rows whose rays cross very different air (measured
    // max 9.2e-3 from the ground, 1.59e-2 from 10 km at 95 deg, the segment ending near the
    // ground); bound 2e-2.
    EXPECT_LE(ev.transmittance.max, 2e-2) << c.name;
  }
}

// With the tables' multiple component the volume gains a fourth block: the multiple component
// scattered into each slice's segment, the difference M(camera) - T M(point) that
// skylut_radiance_to_point adds per point, tabulated per slice and interpolated like the other
// blocks. The single-scattering blocks and the transmittance are those of the tables without it
// (the same kernels: bit for bit), so the volume's radiance minus the single-scattering volume's
// is its multiple part, compared with the per-point lookups' (lut with minus lut without) on the
// segments above. Both approximate the same quantity, so the bounds are their measured
// disagreement (lavapipe, floored at 1e-4 of the noon zenith radiance, one run): median 0.20 %,
// p99 6.8 %, max 10.9 %. The largest are on short segments just above the horizontal (2 m up,
// view zenith 87-89 deg, 100 m: 7.0 % at noon, 10.9 % with the sun low), a small difference of
// two lookups a few metres apart, where the multiple component's sky half has half the other
// tables' texel density in the ray's length (mapping version 4; on the other tables' axis, before
// it, the whole set read p99 4.2 %, max 7.7 %), and on segments that end within 1 % of the ray's ground hit (10 km up looking down, 10 km:
// 7.7 %), where the volume interpolates between a slice before the ground and one clamped to
// it; each camera's median is 0.14-0.27 %. Bounds: median 0.5 %, p99 8 %, max 13 %.
TEST(AerialVolume, AddsTheMultipleComponentOfTheTables) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::approx;
  const generator::BakedTables approx = generator::OpenClGenerator().bake(f.atmosphere, o);
  render::GpuSky with(*f.context, runtime_cpp::make_engine_tables(f.atmosphere, approx.transmittance, approx.scattering));
  render::GpuSky without = gpu_sky();
  const double R = f.atmosphere.bottom_radius_m, H = f.atmosphere.thickness_m();
  accuracy::ErrorAccumulator all;
  for (const Camera& c : kCameras) {
    std::vector<render::SkyQuery> q;
    for (const auto& s : segments_of(c, R, H)) q.push_back(s.query);
    render::QueryOptions volume, tables;
    volume.method = Method::aerial;
    tables.method = Method::lut;
    const render::QueryRun vw = with.evaluate(q, volume), vo = without.evaluate(q, volume);
    const render::QueryRun lw = with.evaluate(q, tables), lo = without.evaluate(q, tables);
    accuracy::ErrorAccumulator e;
    for (std::size_t i = 0; i < q.size(); ++i) {
      atmosphere::Rgb got{}, want{};
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_EQ(vw.results[i].transmittance[ch], vo.results[i].transmittance[ch]) << c.name << " " << i;
        got[ch] = double(vw.results[i].radiance[ch]) - double(vo.results[i].radiance[ch]);
        want[ch] = double(lw.results[i].radiance[ch]) - double(lo.results[i].radiance[ch]);
      }
      const reference::Geometry g{c.altitude_m, std::acos(double(q[i].mu)) * 180 / std::numbers::pi, c.sun_zenith_deg, 0};
      e.add(accuracy::floored_error(got, want, f.floor), g, i);
      all.add(accuracy::floored_error(got, want, f.floor), g, i);
    }
    const accuracy::ErrorStatistics st = e.statistics();
    const render::SkyQuery& w = q[st.max_index];
    std::printf("multiple part, volume vs per point %-9s n %4zu | median %.3f%% p99 %.3f%% max %.3f%% at view zenith "
                "%.1f deg, nu %.2f, %.0f m\n",
                c.name, q.size(), 100 * st.median, 100 * st.p99, 100 * st.max,
                std::acos(double(w.mu)) * 180 / std::numbers::pi, double(w.nu), double(w.distance_m));
    EXPECT_EQ(st.non_finite, 0u) << c.name;
  }
  const accuracy::ErrorStatistics st = all.statistics();
  std::printf("multiple part, all cameras: median %.3f%% p99 %.3f%% max %.3f%%\n", 100 * st.median, 100 * st.p99,
              100 * st.max);
  EXPECT_LE(st.median, 0.005);
  EXPECT_LE(st.p99, 0.08);
  EXPECT_LE(st.max, 0.13);
}

// The limits: a point at the camera sees nothing through a clear transmittance; a second
// evaluation for the same camera and sun reuses the volume.
TEST(AerialVolume, PointAtTheCameraAndReuse) {
  SKIP_IF_UNAVAILABLE();
  render::GpuSky sky = gpu_sky();
  std::vector<render::SkyQuery> q = {{2.0f, 0.1f, 0.5f, 0.3f, 0.0f}, {2.0f, 0.1f, 0.5f, 0.3f, 1000.0f}};
  render::QueryOptions o;
  o.method = Method::aerial;
  const auto a = sky.evaluate(q, o);
  EXPECT_TRUE(a.aerial_built);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_EQ(a.results[0].radiance[ch], 0.0f);
    EXPECT_EQ(a.results[0].transmittance[ch], 1.0f);
    EXPECT_GT(a.results[1].radiance[ch], 0.0f);
    EXPECT_LT(a.results[1].transmittance[ch], 1.0f);
  }
  const auto b = sky.evaluate(q, o);
  EXPECT_FALSE(b.aerial_built);
  EXPECT_EQ(b.results[1].radiance, a.results[1].radiance);
}

TEST(AerialVolume, RefusesQueriesOutsideOneFrame) {
  SKIP_IF_UNAVAILABLE();
  render::GpuSky sky = gpu_sky();
  render::QueryOptions o;
  o.method = Method::aerial;
  std::vector<render::SkyQuery> q = {{2.0f, 0.1f, 0.5f, 0.3f, 1000.0f}, {2.0f, 0.1f, 0.5f, 0.3f, 1000.0f}};
  q[1].altitude_m = 30.0f;
  EXPECT_THROW(sky.evaluate(q, o), std::invalid_argument);
  q[1] = q[0];
  q[1].distance_m = render::kWholeRay;
  EXPECT_THROW(sky.evaluate(q, o), std::invalid_argument);
  q = {{200000.0f, -0.5f, 0.5f, 0.3f, 1000.0f}};
  EXPECT_THROW(sky.evaluate(q, o), std::invalid_argument);
}

}  // namespace
