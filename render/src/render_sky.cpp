// The GPU image of a camera and its comparison with the reference, ray for ray.
#include "skylut/render/render_sky.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/relative_error.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::render {
namespace {

// Queries per dispatch: 2^20 rays keep every buffer at <= 32 MiB (well inside any device's
// maxStorageBufferRange) and the group count at 16384 (< the guaranteed 65535).
constexpr std::size_t kChunkQueries = std::size_t{1} << 20;

struct Timing {
  double gpu_ms = 0.0, wall_ms = 0.0, build_gpu_ms = 0.0;
  bool has_gpu_time = true;
  runtime_cpp::SkyViewSize skyview_size;
};

// Evaluates the rays chunk by chunk into `image` (RGBA, alpha 1 at each ray's pixel).
Timing evaluate_into(render::GpuSky& sky, const Camera& camera, const Sun& sun, const std::vector<PixelRay>& rays,
                     const render::QueryOptions& options, FloatImage& image) {
  Timing t;
  std::vector<render::SkyQuery> chunk;
  for (std::size_t begin = 0; begin < rays.size(); begin += kChunkQueries) {
    const std::size_t end = std::min(rays.size(), begin + kChunkQueries);
    chunk.clear();
    for (std::size_t i = begin; i < end; ++i) chunk.push_back(sky_query(camera, sun, rays[i]));
    // The sky-view texture is built once per frame: with the first chunk, reused by the others.
    render::QueryOptions o = options;
    o.rebuild_skyview = begin == 0;
    const render::QueryRun run = sky.evaluate(chunk, o);
    if (run.skyview_built) t.build_gpu_ms += run.build_timing.gpu_ms_median;
    t.skyview_size = run.skyview_size;
    for (std::size_t i = begin; i < end; ++i) {
      const auto& l = run.results[i - begin].radiance;
      float* p = image.at(rays[i].x_px, rays[i].y_px);
      p[0] = l[0], p[1] = l[1], p[2] = l[2], p[3] = 1.0f;
    }
    t.gpu_ms += run.timing.gpu_ms_median;
    t.wall_ms += run.timing.wall_ms;
    if (run.timing.gpu_ms.empty()) t.has_gpu_time = false;
  }
  return t;
}

}  // namespace

atmosphere::Rgb ground_radiance(const GroundLight& ground, const reference::Geometry& ray) {
  atmosphere::Rgb out{};
  if (!ground.sampler) return out;
  const runtime_cpp::SampledSky view = ground.sampler->sample_transmittance(ray.altitude_m, ray.view_zenith_deg);
  if (!view.hits_ground) return out;
  // The point hit: distance d to the ground, the sun's zenith cosine there.
  const double deg = std::numbers::pi / 180.0;
  const double R = ground.sampler->atmosphere().bottom_radius_m;
  const double h = std::max(ray.altitude_m, 0.0);
  const double mu = std::cos(ray.view_zenith_deg * deg);
  const double d = shared_math::f64::skylut_distance_to_ground(R, h, mu);
  const double mu_s = shared_math::f64::skylut_zenith_cosine_at_distance(
      R, h, mu, std::cos(ray.sun_zenith_deg * deg), reference::view_sun_cosine(ray), d);
  const atmosphere::Rgb sun = ground.sampler->sun_irradiance(0.0, std::acos(mu_s) / deg, 0.0, 0.0);
  atmosphere::Rgb sky{};
  const std::size_t n = ground.sky.size();
  const double x = shared_math::f64::skylut_ground_sky_position(mu_s, ground.sky_mu_s_lo, double(n));
  if (n >= 2 && x >= 0.0) {
    const std::size_t i = std::min(static_cast<std::size_t>(x), n - 2);
    const double f = x - double(i);
    for (int c = 0; c < 3; ++c) sky[c] = (1.0 - f) * ground.sky[i][c] + f * ground.sky[i + 1][c];
  }
  for (int c = 0; c < 3; ++c)
    out[c] = view.transmittance[c] * ground.albedo[c] / std::numbers::pi * (sun[c] + sky[c]);
  return out;
}

RenderedSky render_sky(render::GpuSky& sky, const Camera& camera, const Sun& sun,
                       const render::QueryOptions& options, bool want_sky, const GroundLight* ground) {
  validate_camera(camera);
  validate_sun(sun);
  RenderedSky out;
  out.rays = camera_rays(camera);
  render::QueryOptions o = options;
  o.radiance_only = true;
  out.image = FloatImage(camera.width_px, camera.height_px, 4);
  const Timing t = evaluate_into(sky, camera, sun, out.rays, o, out.image);
  out.gpu_ms = t.gpu_ms;
  out.wall_ms = t.wall_ms;
  out.build_gpu_ms = t.build_gpu_ms;
  out.skyview_size = t.skyview_size;
  out.has_gpu_time = t.has_gpu_time && !out.rays.empty();
  if (want_sky && o.sun_disc) {
    o.sun_disc = false;
    o.repetitions = 1;  // not timed
    out.sky_image = FloatImage(camera.width_px, camera.height_px, 4);
    evaluate_into(sky, camera, sun, out.rays, o, *out.sky_image);
  } else if (want_sky && ground) {
    out.sky_image = out.image;
  }
  if (ground)
    for (const PixelRay& ray : out.rays) {
      const atmosphere::Rgb l = ground_radiance(*ground, reference_geometry(camera, sun, ray));
      float* p = out.image.at(ray.x_px, ray.y_px);
      for (int c = 0; c < 3; ++c) p[c] += static_cast<float>(l[c]);
    }
  return out;
}

Comparison compare_with_reference(const reference::ReferenceIntegrator& reference, const Camera& camera, const Sun& sun,
                                  const RenderedSky& rendered, unsigned threads,
                                  const std::function<void(std::size_t, std::size_t)>& progress,
                                  bool rayleigh, bool mie) {
  Comparison c;
  c.error = FloatImage(camera.width_px, camera.height_px, 2);
  const reference::SkySample noon = reference.evaluate(reference::Geometry{0.0, 0.0, 0.0, 0.0});
  c.noon_radiance = noon.radiance;
  // In chunks of kChunkQueries rays, so that the reference's results (~130 bytes each) never
  // all live at once.
  const FloatImage& sky_image = rendered.sky();
  const std::size_t total = rendered.rays.size();
  // The floor kErrorFloorOfNoon x noon per channel (skylut/accuracy/splits.hpp's).
  const atmosphere::Rgb floor = accuracy::noon_floor(c.noon_radiance);
  auto held = [&](const reference::SkySample& r) -> atmosphere::Rgb {
    return {(rayleigh ? r.rayleigh[0] : 0.0) + (mie ? r.mie[0] : 0.0),
            (rayleigh ? r.rayleigh[1] : 0.0) + (mie ? r.mie[1] : 0.0),
            (rayleigh ? r.rayleigh[2] : 0.0) + (mie ? r.mie[2] : 0.0)};
  };
  accuracy::ErrorAccumulator errors;
  errors.reserve(total);
  std::vector<reference::Geometry> geometries;
  for (std::size_t begin = 0; begin < total; begin += kChunkQueries) {
    const std::size_t end = std::min(total, begin + kChunkQueries);
    geometries.clear();
    for (std::size_t i = begin; i < end; ++i) geometries.push_back(reference_geometry(camera, sun, rendered.rays[i]));
    std::function<void(std::size_t, std::size_t)> chunk_progress;
    if (progress) chunk_progress = [&](std::size_t done, std::size_t) { progress(begin + done, total); };
    const std::vector<reference::SkySample> refs = reference::evaluate_batch(reference, geometries, threads, chunk_progress);
    for (std::size_t i = begin; i < end; ++i) {
      const reference::SkySample& ref = refs[i - begin];
      const PixelRay& ray = rendered.rays[i];
      const float* got = sky_image.at(ray.x_px, ray.y_px);
      // A NaN or Inf from the GPU (or the reference) is an infinite error: the worst pixel.
      const accuracy::GeometryError e = accuracy::floored_error({got[0], got[1], got[2]}, held(ref), floor);
      errors.add(e, geometries[i - begin], i);
      c.reference_max_error_estimate = std::max(c.reference_max_error_estimate, ref.error_estimate);
      float* p = c.error.at(ray.x_px, ray.y_px);
      p[0] = static_cast<float>(e.error);
      p[1] = 1.0f;
    }
  }
  const accuracy::ErrorStatistics s = errors.statistics();
  c.count = s.count;
  c.median = s.median;
  c.p99 = s.p99;
  c.max = s.max;
  c.non_finite = s.non_finite;
  if (s.count > 0) {
    // The worst ray's values: the rendered pixel, and the reference evaluated there again
    // (deterministic: the same value evaluate_batch gave).
    const PixelRay& ray = rendered.rays[s.max_index];
    const float* got = sky_image.at(ray.x_px, ray.y_px);
    c.max_at = {ray.x_px, ray.y_px, s.max_at, {got[0], got[1], got[2]}, held(reference.evaluate(s.max_at))};
  }
  return c;
}

}  // namespace skylut::render
