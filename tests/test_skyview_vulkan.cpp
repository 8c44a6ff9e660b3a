// The sky-view stages (runtime_glsl/skylut_skyview.glsl) on Vulkan (lavapipe here): the sky-view
// texture built from the default `earth` tables and sampled per ray, against the per-pixel
// tables (the same lookups, evaluated per ray) and against the double reference. The horizon
// and the sun's neighbourhood get rays of their own. Skips without a Vulkan or OpenCL device.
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
#include "skylut/runtime_cpp/skyview.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
using render::Method;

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
    // Tolerance 1e-6: its error estimate is far below the table errors compared here.
    x.reference.emplace(x.atmosphere, reference::ReferenceOptions{1e-6});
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

double radians(double deg) { return deg * std::numbers::pi / 180.0; }
double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

struct Camera {
  const char* name;
  double altitude_m;
  double sun_zenith_deg;
};

// Ground at noon and at sunset, an airliner, low orbit, and a camera in the planet's shadow
// (sun 96 deg from the zenith at 30 km: the shadow-exit path of skylut_view_ray_scattering).
const Camera kCameras[] = {
    {"noon", 2.0, 30.0}, {"sunset", 2.0, 88.0}, {"10km", 10000.0, 60.0}, {"space", 400000.0, 45.0}, {"shadow", 30000.0, 96.0},
};

// View rays of one camera as reference geometries: a grid of view zeniths and azimuths from the
// sun, plus rays within 0.01 .. 1 deg of the geometric horizon (both sides) and within 0.05 .. 3
// deg of the sun.
std::vector<reference::Geometry> rays_of(const Camera& c, double bottom_radius_m) {
  std::vector<reference::Geometry> g;
  for (double vz = 0.5; vz < 180.0; vz += 3.0)
    for (double az = 0.0; az <= 180.0; az += 7.5) g.push_back({c.altitude_m, vz, c.sun_zenith_deg, az});
  const double r = bottom_radius_m + c.altitude_m;
  const double horizon_deg = 180.0 - degrees(std::asin(bottom_radius_m / r));
  for (double d : {-1.0, -0.3, -0.1, -0.01, 0.01, 0.1, 0.3, 1.0})
    for (double az : {0.0, 30.0, 90.0, 150.0, 180.0}) g.push_back({c.altitude_m, horizon_deg + d, c.sun_zenith_deg, az});
  for (double d : {0.05, 0.2, 0.5, 1.0, 3.0})
    for (double dz : {-1.0, 0.0, 1.0}) {
      const double vz = c.sun_zenith_deg + dz * d;
      if (vz <= 0.0 || vz >= 180.0) continue;
      // The azimuth that puts the ray about d deg from the sun (exact for dz = 0 at small d).
      const double s = std::sin(radians(c.sun_zenith_deg)) * std::sin(radians(vz));
      const double az = dz == 0.0 && s > 1e-6 ? degrees(std::acos(std::clamp(
                                                  (std::cos(radians(d)) - std::cos(radians(c.sun_zenith_deg)) * std::cos(radians(vz))) / s, -1.0, 1.0)))
                                              : 0.0;
      g.push_back({c.altitude_m, vz, c.sun_zenith_deg, az});
    }
  return g;
}

std::vector<render::SkyQuery> queries_of(const std::vector<reference::Geometry>& set) {
  std::vector<render::SkyQuery> q;
  for (const auto& g : set) {
    const double vz = radians(g.view_zenith_deg), sz = radians(g.sun_zenith_deg), az = radians(g.azimuth_deg);
    q.push_back({static_cast<float>(g.altitude_m), static_cast<float>(std::cos(vz)), static_cast<float>(std::cos(sz)),
                 static_cast<float>(std::clamp(std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az), -1.0, 1.0)),
                 render::kWholeRay});
  }
  return q;
}

std::vector<atmosphere::Rgb> radiance(render::GpuSky& sky, const std::vector<render::SkyQuery>& q, Method method,
                                      int refinement = render::kDefaultSkyViewRefinement) {
  render::QueryOptions o;
  o.method = method;
  o.radiance_only = true;
  o.skyview_refinement = refinement;
  const render::QueryRun run = sky.evaluate(q, o);
  std::vector<atmosphere::Rgb> out;
  for (const auto& r : run.results) out.push_back({r.radiance[0], r.radiance[1], r.radiance[2]});
  return out;
}

// Floored relative errors (docs/accuracy.md) of `got` against `want`.
accuracy::ErrorStatistics compare(const std::vector<atmosphere::Rgb>& got, const std::vector<atmosphere::Rgb>& want,
                                  const std::vector<reference::Geometry>& set) {
  accuracy::ErrorAccumulator e;
  for (std::size_t i = 0; i < got.size(); ++i) e.add(accuracy::floored_error(got[i], want[i], fixture().floor), set[i], i);
  return e.statistics();
}

void print(const char* what, const char* camera, const accuracy::ErrorStatistics& s) {
  std::printf("%-28s %-7s n %zu median %.3g p99 %.3g max %.3g (view zenith %.3f, azimuth %.2f)\n", what, camera,
              s.count, s.median, s.p99, s.max, s.max_at.view_zenith_deg, s.max_at.azimuth_deg);
}

bool inside_and_sun_up(const Camera& c) { return c.altitude_m < 100000.0 && c.sun_zenith_deg <= 90.0; }

// The twilight march's weight for a ray from a camera inside the atmosphere (shared math, in
// float as the runtime computes it): where it is above 0 the per-pixel sky is the march's.
float march_weight(const reference::Geometry& g, double bottom_radius_m, double thickness_m) {
  namespace sm = shared_math::f32;
  const double vz = g.view_zenith_deg * std::numbers::pi / 180.0, sz = g.sun_zenith_deg * std::numbers::pi / 180.0;
  const double az = g.azimuth_deg * std::numbers::pi / 180.0;
  const float R = float(bottom_radius_m), H = float(thickness_m), h = float(g.altitude_m);
  const float mu = float(std::cos(vz)), mu_s = float(std::cos(sz));
  const float nu = float(std::cos(vz) * std::cos(sz) + std::sin(vz) * std::sin(sz) * std::cos(az));
  const bool ground = sm::skylut_ray_hits_ground(R, h, mu);
  return sm::skylut_lit_march_weight(R, h, mu, mu_s, nu, sm::skylut_distance_to_end(R, H, h, mu, ground), ground);
}

// For a camera inside the atmosphere the texture's nodes include the table's (the view axis is
// the table's at the camera's altitude, the azimuth axis its view-sun axis, the values its log
// encoding), so bilinear filtering of the texture reproduces the table's trilinear lookup at
// every refinement. What is left is float32 rounding of the mapping's round trip and of the
// re-encoding: measured max 3.9e-6 (noon, 1555 rays); bound 2e-5. From space the sun's zenith
// cosine at the entry point varies across a node's cell (the table's sun axis is not one of the
// texture's): measured max 9.1e-4 at refinement 2; bound 2e-3. Where the twilight march runs
// (march weight > 0) the per-pixel sky is the march's, which the texture's nodes sample but do
// not interpolate exactly: measured max 5.9e-3 at refinement 1, 2.9e-3 at 4 (sunset); bound 1e-2.
void expect_reproduces_the_per_pixel_tables(render::GpuSky& sky, const char* tables_name) {
  const double R = fixture().atmosphere.bottom_radius_m, H = fixture().atmosphere.thickness_m();
  for (const Camera& c : kCameras) {
    if (c.sun_zenith_deg > 90.0) continue;
    const auto set = rays_of(c, R);
    const auto q = queries_of(set);
    const auto tables = radiance(sky, q, Method::lut);
    for (int k : {1, 2, 4}) {
      if (!inside_and_sun_up(c) && k != 2) continue;
      const auto sv = radiance(sky, q, Method::skyview, k);
      const auto s = compare(sv, tables, set);
      print(("sky-view x" + std::to_string(k) + " vs " + tables_name).c_str(), c.name, s);
      EXPECT_EQ(s.non_finite, 0u) << c.name;
      std::size_t over = 0, marched = 0;
      for (std::size_t i = 0; i < set.size(); ++i) {
        const bool march = inside_and_sun_up(c) && march_weight(set[i], R, H) > 0.0f;
        marched += march ? 1 : 0;
        const double bound = march ? 1e-2 : inside_and_sun_up(c) ? 2e-5 : 2e-3;
        over += accuracy::floored_error(sv[i], tables[i], fixture().floor).error > bound ? 1 : 0;
      }
      std::printf("  %zu of %zu rays marched\n", marched, set.size());
      EXPECT_EQ(over, 0u) << c.name << " refinement " << k;
    }
  }
}

TEST(SkyView, ReproducesThePerPixelTablesWithTheSunUp) {
  SKIP_IF_UNAVAILABLE();
  render::GpuSky sky = gpu_sky();
  expect_reproduces_the_per_pixel_tables(sky, "tables");
}

// With the multiple component the texture has a third block of columns (skylut_skyview_blocks),
// built and sampled through the same nodes: the same bounds hold.
TEST(SkyView, ReproducesThePerPixelTablesWithMultipleScattering) {
  SKIP_IF_UNAVAILABLE();
  Fixture& f = fixture();
  generator::BakeOptions o;
  o.multiple_scattering = generator::MultipleScattering::approx;
  const generator::BakedTables approx = generator::OpenClGenerator().bake(f.atmosphere, o);
  const runtime_cpp::EngineTables tables =
      runtime_cpp::make_engine_tables(f.atmosphere, approx.transmittance, approx.scattering);
  EXPECT_EQ(runtime_cpp::skyview_size(tables.params, 2).blocks, 3);
  render::GpuSky sky(*f.context, tables);
  expect_reproduces_the_per_pixel_tables(sky, "approx tables");
}

// Against the reference: the sun-up target (p99 <= 1 %) and no loss against the tables (measured:
// the same p99 inside, +1e-4 from space at refinement 2; bound 1e-3) where the twilight march
// does not run. At sunset it runs for every ray and the texture interpolates it over the
// table's axes: measured p99 3.85e-3 against the per-pixel 1.09e-3; bound +4e-3. In the
// planet's shadow (sun 96 deg) the per-pixel march is at p99 0.31 %, and the texture, whose
// nodes are too far apart for the shadow's edge, at 8.2 % (11.1 % if its nodes took the tables
// alone, 12.6 % before the march): bound 10 %.
TEST(SkyView, MatchesTheReferenceAsTheTablesDo) {
  SKIP_IF_UNAVAILABLE();
  render::GpuSky sky = gpu_sky();
  for (const Camera& c : kCameras) {
    const auto set = rays_of(c, fixture().atmosphere.bottom_radius_m);
    const auto q = queries_of(set);
    std::vector<atmosphere::Rgb> want;
    for (const auto& r : reference::evaluate_batch(*fixture().reference, set)) want.push_back(r.radiance);
    const auto lut = compare(radiance(sky, q, Method::lut), want, set);
    const auto sv = compare(radiance(sky, q, Method::skyview), want, set);
    print("tables vs reference", c.name, lut);
    print("sky-view vs reference", c.name, sv);
    EXPECT_EQ(sv.non_finite, 0u) << c.name;
    bool march = false;
    for (const auto& g : set)
      march = march || march_weight(g, fixture().atmosphere.bottom_radius_m, fixture().atmosphere.thickness_m()) > 0.0f;
    if (c.sun_zenith_deg <= 90.0) {
      EXPECT_LE(sv.p99, 0.01) << c.name;
      EXPECT_LE(sv.p99, lut.p99 + (march && inside_and_sun_up(c) ? 4e-3 : 1e-3)) << c.name;
    } else {
      EXPECT_LE(sv.p99, 0.1) << c.name;
    }
  }
}

// The sun disc is added per pixel with the view ray's transmittance from the transmittance
// table, as the per-pixel path adds it: rays inside the disc (0.1 and 0.2 deg from its centre,
// radius 0.2666 deg) carry the disc in both, to the same rounding bound as the sky.
TEST(SkyView, AddsTheSunDiscAnalytically) {
  SKIP_IF_UNAVAILABLE();
  render::GpuSky sky = gpu_sky();
  std::vector<reference::Geometry> set;
  for (double off : {0.0, 0.1, 0.2}) set.push_back({2.0, 60.0 + off, 60.0, 0.0});
  set.push_back({2.0, 60.5, 60.0, 0.0});  // outside the disc
  const auto q = queries_of(set);
  render::QueryOptions o;
  o.radiance_only = true;
  o.sun_disc = true;
  o.method = Method::lut;
  const auto lut = sky.evaluate(q, o);
  o.method = Method::skyview;
  const auto sv = sky.evaluate(q, o);
  const auto no_disc = radiance(sky, q, Method::skyview);
  for (std::size_t i = 0; i < q.size(); ++i) {
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(sv.results[i].radiance[ch], lut.results[i].radiance[ch], 2e-5 * lut.results[i].radiance[ch]) << i;
      if (i < 3) EXPECT_GT(sv.results[i].radiance[ch], 100.0 * no_disc[i][ch]) << "the disc outshines the sky " << i;
      else EXPECT_FLOAT_EQ(sv.results[i].radiance[ch], static_cast<float>(no_disc[i][ch])) << "no disc outside it";
    }
  }
}

TEST(SkyView, RefusesQueriesOfMoreThanOneFrame) {
  SKIP_IF_UNAVAILABLE();
  render::GpuSky sky = gpu_sky();
  auto q = queries_of({{2.0, 80.0, 30.0, 0.0}, {2.0, 70.0, 30.0, 10.0}});
  q[1].altitude_m = 500.0f;
  render::QueryOptions o;
  o.method = Method::skyview;
  EXPECT_THROW(sky.evaluate(q, o), std::invalid_argument);
  q[1] = q[0];
  q[1].distance_m = 1000.0f;
  EXPECT_THROW(sky.evaluate(q, o), std::invalid_argument);
  q[1] = q[0];
  o.skyview_refinement = 0;
  EXPECT_THROW(sky.evaluate(q, o), std::invalid_argument);
  o.skyview_refinement = 2;
  EXPECT_EQ(sky.evaluate(q, o).results.size(), 2u);
}

}  // namespace
