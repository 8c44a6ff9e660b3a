// `skylut render`'s two computations: the image of a camera's view rays evaluated by the GLSL
// runtime on Vulkan (GpuSky), and the same rays evaluated by the double reference, with the
// relative error per pixel and its statistics.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "skylut/accuracy/splits.hpp"
#include "skylut/render/camera_rays.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/render/image_output.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/reference/reference.hpp"

namespace skylut::render {

struct RenderedSky {
  std::vector<PixelRay> rays;  // every pixel that has a ray, row by row
  // width x height, RGBA: the radiance as rendered (E/sr, E the atmosphere's solar
  // irradiance), alpha 1 where a ray exists, 0 (and black) where not.
  FloatImage image;
  // The same without the sun disc and the lit ground (what the reference computes): only when
  // either was drawn and the sky was asked for; otherwise `image` is the sky.
  std::optional<FloatImage> sky_image;
  const FloatImage& sky() const { return sky_image ? *sky_image : image; }
  // GPU time of the evaluation shader, summed over the chunks a large image is cut into (each
  // chunk's median over the repetitions); has_gpu_time false when the device has none.
  double gpu_ms = 0.0;
  bool has_gpu_time = false;
  double wall_ms = 0.0;  // host wall time of the dispatches (submit to fence)
  // Method::skyview: the GPU time of the frame's sky-view build (median over the repetitions;
  // gpu_ms is then the per-pixel pass alone) and the texture's size; 0 for other methods.
  double build_gpu_ms = 0.0;
  runtime_cpp::SkyViewSize skyview_size;
};

// A Lambertian ground lit by the sun and the sky (`skylut render --ground-albedo`), seen through
// each ground ray's transmittance: albedo / pi x (E T_sun mu_s + the sky's irradiance at the
// point's sun cosine mu_s), interpolated from `sky` (runtime_cpp::ground_sky_irradiance over
// sky_mu_s_lo .. 1; 0 below). The sampler (the same tables) gives the direct sun at each point
// hit and the view ray's transmittance; it must outlive the call.
struct GroundLight {
  atmosphere::Rgb albedo{};
  const runtime_cpp::CpuSampler* sampler = nullptr;
  std::vector<atmosphere::Rgb> sky;
  double sky_mu_s_lo = runtime_cpp::kGroundSkyMuLo;
};
// The ground's radiance along one ray (0 where it does not hit the ground), E/sr.
atmosphere::Rgb ground_radiance(const GroundLight& ground, const reference::Geometry& ray);

// Evaluates every pixel's ray: radiance_only is forced on; with want_sky and options.sun_disc
// the rays are evaluated a second time without the disc (for compare_with_reference). With
// `ground` its light is added to `image` (not to the sky that compare_with_reference reads).
RenderedSky render_sky(render::GpuSky& sky, const Camera& camera, const Sun& sun,
                       const render::QueryOptions& options, bool want_sky = false,
                       const GroundLight* ground = nullptr);

struct ErrorAt {
  int x_px = 0, y_px = 0;
  reference::Geometry geometry;
  std::array<double, 3> rendered{}, reference{};
};

struct Comparison {
  // width x height, 2 channels: (relative error, 1) where a ray exists, (0, 0) where not.
  FloatImage error;
  std::size_t count = 0;            // pixels compared
  double median = 0, p99 = 0, max = 0;  // rank min(n - 1, floor(q n)) of the sorted errors
  // Pixels whose rendered or reference value is NaN or Inf: each an infinite error (so max is
  // +inf and max_at the first of them).
  std::size_t non_finite = 0;
  ErrorAt max_at;
  std::array<double, 3> noon_radiance{};  // floor = 1e-4 x this, per channel
  double reference_max_error_estimate = 0.0;
};

// The floor of the relative error, as a fraction of the reference's noon zenith radiance
// (ground, view and sun at the zenith): the rule of docs/accuracy.md.
inline constexpr double kErrorFloorOfNoon = accuracy::kFloorOfNoon;

// Per pixel: max over channels of |rendered - reference| / max(reference, 1e-4 x noon), on
// the sky radiance (no sun disc), by skylut::accuracy's rules (a NaN or Inf is +inf). `progress(done, total)` as evaluate_batch calls it. The
// reference holds the components the image shows (`rayleigh`, `mie`: a scene profile's tables
// may leave one out, docs/profiles.md).
Comparison compare_with_reference(const reference::ReferenceIntegrator& reference, const Camera& camera, const Sun& sun,
                                  const RenderedSky& rendered, unsigned threads = 0,
                                  const std::function<void(std::size_t, std::size_t)>& progress = {},
                                  bool rayleigh = true, bool mie = true);

}  // namespace skylut::render
