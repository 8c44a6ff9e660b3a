// `skylut bench --frames`: the sky pass of whole frames per runtime path, GPU-timed, with its
// error against the reference on a fixed pixel subsample.
#include "skylut/bench/frame_bench.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut/bench/bench_suite.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/reference/reference.hpp"
#include "skylut/render/camera_rays.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/render/render_sky.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct View {
  const char* name;
  render::Camera camera;  // size set per row
  render::Sun sun;
};

// The views: a ground camera at noon and at sunset (the sun in the frame, 2 deg up), an airliner
// at 10 km, and a camera in low orbit (400 km) looking at the limb (its horizon is 109.8 deg
// from the zenith). The sun is up in all of them, so the errors are sun-up errors.
std::vector<View> views(bool quick) {
  auto cam = [](double altitude_m, double zenith_deg, double azimuth_deg, double fov_deg) {
    render::Camera c;
    c.projection = render::Projection::perspective;
    c.altitude_m = altitude_m;
    c.view_zenith_deg = zenith_deg;
    c.view_azimuth_deg = azimuth_deg;
    c.fov_deg = fov_deg;
    return c;
  };
  std::vector<View> v = {
      {"noon", cam(2.0, 75.0, 0.0, 90.0), {30.0, 40.0}},
      {"sunset", cam(2.0, 85.0, 0.0, 90.0), {88.0, 10.0}},
      {"10km", cam(10000.0, 90.0, 0.0, 90.0), {60.0, 90.0}},
      {"space", cam(400000.0, 105.0, 0.0, 90.0), {45.0, 60.0}},
  };
  if (quick) return {v[0], v[3]};
  return v;
}

// Pixels of the error subsample: a grid of nx x ny pixel centres spread over the image.
std::vector<std::pair<int, int>> subsample(int width, int height, int nx, int ny) {
  std::vector<std::pair<int, int>> px;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      px.push_back({static_cast<int>((i + 0.5) * width / nx), static_cast<int>((j + 0.5) * height / ny)});
  return px;
}

}  // namespace

FrameBench run_frame_bench(const atmosphere::Atmosphere& atmosphere, const FrameBenchOptions& o) {
  const auto t0 = Clock::now();
  const auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  FrameBench out;
  out.quick = o.quick;
  out.repetitions = o.repetitions;
  out.atmosphere = atmosphere.name;
  out.date_utc = utc_now();
  vulkan::ComputeContext context = vulkan::ComputeContext::create();
  out.vulkan_device = context.device_name();
  out.vulkan_driver = context.driver_info();
  if (!context.has_timestamps())
    throw vulkan::VulkanError("the Vulkan device's compute queue has no timestamps: frames cannot be timed");
  const generator::OpenClGenerator generator(o.opencl_device);
  out.opencl_device = generator.device_name();
  say("devices: OpenCL " + out.opencl_device + ", Vulkan " + out.vulkan_device + "; baking the default tables");
  const generator::BakedTables baked = generator.bake(atmosphere, generator::BakeOptions{});
  runtime_cpp::EngineTables tables = runtime_cpp::make_engine_tables(atmosphere, baked.transmittance, baked.scattering);
  {
    const auto& p = tables.params;
    char buf[128];
    std::snprintf(buf, sizeof buf, "T %.0fx%.0f, S %.0fx%.0fx%.0fx%.0f (r x mu x mu_s x nu)", p.transmittance_size_mu,
                  p.transmittance_size_r, p.scattering_size_r, p.scattering_size_mu, p.scattering_size_mu_s,
                  p.scattering_size_nu);
    out.tables = buf;
  }
  render::GpuSky sky(context, std::move(tables));
  say("baking the tables with the multiple component (--multiple-scattering approx)");
  generator::BakeOptions with_multiple;
  with_multiple.multiple_scattering = generator::MultipleScattering::approx;
  const generator::BakedTables baked_ms = generator.bake(atmosphere, with_multiple);
  render::GpuSky sky_ms(context, runtime_cpp::make_engine_tables(atmosphere, baked_ms.transmittance, baked_ms.scattering));
  const reference::ReferenceIntegrator reference(atmosphere, reference::ReferenceOptions{o.tolerance});
  const atmosphere::Rgb floor =
      accuracy::noon_floor(reference.evaluate(reference::Geometry{0.0, 0.0, 0.0, 0.0}).radiance);

  const std::vector<std::pair<int, int>> sizes =
      o.quick ? std::vector<std::pair<int, int>>{{320, 180}} : std::vector<std::pair<int, int>>{{1280, 720}, {1920, 1080}};
  const std::vector<int> refinements = o.quick ? std::vector<int>{render::kDefaultSkyViewRefinement} : std::vector<int>{1, 2, 4};
  const int grid_x = o.quick ? 32 : 64, grid_y = o.quick ? 18 : 36;

  for (const auto& [width, height] : sizes) {
    for (const View& view : views(o.quick)) {
      render::Camera camera = view.camera;
      camera.width_px = width;
      camera.height_px = height;
      // The reference on the subsample, once per view and size (every method is compared with it).
      const std::vector<render::PixelRay> rays = render::camera_rays(camera);
      std::map<std::pair<int, int>, std::size_t> ray_at;
      for (std::size_t i = 0; i < rays.size(); ++i) ray_at[{rays[i].x_px, rays[i].y_px}] = i;
      std::vector<render::PixelRay> sample_rays;
      std::vector<reference::Geometry> geometries;
      for (const auto& px : subsample(width, height, grid_x, grid_y)) {
        const auto it = ray_at.find(px);
        if (it == ray_at.end()) continue;
        sample_rays.push_back(rays[it->second]);
        geometries.push_back(render::reference_geometry(camera, view.sun, rays[it->second]));
      }
      const std::vector<reference::SkySample> want = reference::evaluate_batch(reference, geometries, o.threads);

      struct Run {
        render::Method method;
        int refinement;
      };
      std::vector<Run> runs;
      for (int k : refinements) runs.push_back({render::Method::skyview, k});
      runs.push_back({render::Method::lut, 0});
      runs.push_back({render::Method::raymarch, 0});
      for (const Run& run : runs) {
        render::QueryOptions q;
        q.method = run.method;
        q.sun_disc = true;  // what an engine draws; the error is taken on the sky without it
        q.repetitions = o.repetitions;
        if (run.method == render::Method::skyview) q.skyview_refinement = run.refinement;
        const render::RenderedSky r = render::render_sky(sky, camera, view.sun, q, true);
        FrameRow row;
        row.method = render::to_string(run.method);
        row.view = view.name;
        row.width = width;
        row.height = height;
        row.refinement = run.refinement;
        if (run.method == render::Method::skyview)
          row.config = std::to_string(r.skyview_size.width()) + "x" + std::to_string(r.skyview_size.height());
        else if (run.method == render::Method::raymarch)
          row.config = std::to_string(q.view_steps) + "x" + std::to_string(q.light_steps);
        else
          row.config = "hardware";
        row.build_ms = r.build_gpu_ms;
        row.pixel_ms = r.gpu_ms;
        row.frame_ms = row.build_ms + row.pixel_ms;
        accuracy::ErrorAccumulator errors;
        const render::FloatImage& image = r.sky();
        for (std::size_t i = 0; i < sample_rays.size(); ++i) {
          const float* got = image.at(sample_rays[i].x_px, sample_rays[i].y_px);
          errors.add(accuracy::floored_error({got[0], got[1], got[2]}, want[i].radiance, floor), geometries[i], i);
        }
        const accuracy::ErrorStatistics s = errors.statistics();
        row.rel_err_median = s.median;
        row.rel_err_p99 = s.p99;
        row.rel_err_max = s.max;
        row.error_pixels = s.count;
        char line[256];
        std::snprintf(line, sizeof line, "%dx%d %-6s %-8s %-9s frame %8.2f ms (build %6.3f, pixels %8.2f), p99 %.3g %%",
                      width, height, view.name, row.method.c_str(), row.config.c_str(), row.frame_ms, row.build_ms,
                      row.pixel_ms, 100.0 * row.rel_err_p99);
        say(line);
        out.rows.push_back(row);
        if (run.method == render::Method::raymarch ||
            (run.method == render::Method::skyview && run.refinement != render::kDefaultSkyViewRefinement))
          continue;
        // The same path on the tables with the multiple component: its cost (its error against
        // the full sky: `skylut bench --multiple-scattering`).
        const render::RenderedSky m = render::render_sky(sky_ms, camera, view.sun, q, true);
        MultipleScatteringFrameRow mr;
        mr.method = row.method;
        mr.config = row.config;
        mr.view = row.view;
        mr.width = width;
        mr.height = height;
        mr.build_ms = m.build_gpu_ms;
        mr.pixel_ms = m.gpu_ms;
        mr.frame_ms = mr.build_ms + mr.pixel_ms;
        mr.single_frame_ms = row.frame_ms;
        std::snprintf(line, sizeof line, "%dx%d %-6s %-8s %-9s with the multiple component: frame %8.2f ms (%.2fx)",
                      width, height, view.name, mr.method.c_str(), mr.config.c_str(), mr.frame_ms,
                      mr.frame_ms / mr.single_frame_ms);
        say(line);
        out.multiple_scattering.push_back(mr);
      }
    }
  }
  out.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

namespace {

nlohmann::ordered_json row_json(const FrameRow& r) {
  nlohmann::ordered_json j;
  j["method"] = r.method;
  j["config"] = r.config;
  j["width"] = r.width;
  j["height"] = r.height;
  j["frame_ms"] = r.frame_ms;
  j["build_ms"] = r.build_ms;
  j["pixel_ms"] = r.pixel_ms;
  j["rel_err_median"] = r.rel_err_median;
  j["rel_err_p99"] = r.rel_err_p99;
  j["rel_err_max"] = r.rel_err_max;
  j["view"] = r.view;
  j["refinement"] = r.refinement;
  j["error_pixels"] = r.error_pixels;
  return j;
}

const FrameRow* find_row(const FrameBench& b, const std::string& method, const std::string& view, int width,
                         int refinement) {
  for (const FrameRow& r : b.rows)
    if (r.method == method && r.view == view && r.width == width && r.refinement == refinement) return &r;
  return nullptr;
}

// The targets at the largest size (docs/benchmarks.md "Whole frames"), per view: sky-view frame
// over the ray-march's and the tables', its p99 and the ray-march's p99 over it.
struct TargetCheck {
  std::string view;
  int width = 0, height = 0;
  double vs_raymarch = 0, vs_lut = 0, p99 = 0, raymarch_p99_ratio = 0;
};

std::vector<TargetCheck> target_checks(const FrameBench& b) {
  std::vector<TargetCheck> out;
  int width = 0;
  for (const FrameRow& r : b.rows) width = std::max(width, r.width);
  std::vector<std::string> seen;
  for (const FrameRow& r : b.rows) {
    if (r.width != width || r.method != "skyview" || r.refinement != render::kDefaultSkyViewRefinement) continue;
    const FrameRow* lut = find_row(b, "lut", r.view, width, 0);
    const FrameRow* ray = find_row(b, "raymarch", r.view, width, 0);
    if (!lut || !ray) continue;
    TargetCheck t;
    t.view = r.view;
    t.width = r.width;
    t.height = r.height;
    t.vs_raymarch = r.frame_ms / ray->frame_ms;
    t.vs_lut = r.frame_ms / lut->frame_ms;
    t.p99 = r.rel_err_p99;
    t.raymarch_p99_ratio = r.rel_err_p99 > 0 ? ray->rel_err_p99 / r.rel_err_p99 : 0.0;
    out.push_back(t);
  }
  return out;
}

}  // namespace

std::string frames_json(const FrameBench& b) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const FrameRow& r : b.rows) rows.push_back(row_json(r));
  return rows.dump(2) + "\n";
}

std::string frames_run_json(const FrameBench& b) {
  nlohmann::ordered_json j;
  j["date_utc"] = b.date_utc;
  j["quick"] = b.quick;
  j["atmosphere"] = b.atmosphere;
  j["tables"] = b.tables;
  j["opencl_device"] = b.opencl_device;
  j["vulkan_device"] = b.vulkan_device;
  j["vulkan_driver"] = b.vulkan_driver;
  j["repetitions"] = b.repetitions;
  j["wall_s"] = b.wall_s;
  nlohmann::ordered_json targets = nlohmann::ordered_json::array();
  for (const TargetCheck& t : target_checks(b))
    targets.push_back({{"view", t.view},
                       {"width", t.width},
                       {"height", t.height},
                       {"skyview_over_raymarch_frame", t.vs_raymarch},
                       {"skyview_over_lut_frame", t.vs_lut},
                       {"skyview_rel_err_p99", t.p99},
                       {"raymarch_over_skyview_p99", t.raymarch_p99_ratio}});
  j["targets"] = targets;
  nlohmann::ordered_json multiple = nlohmann::ordered_json::array();
  for (const MultipleScatteringFrameRow& r : b.multiple_scattering)
    multiple.push_back({{"method", r.method},
                        {"config", r.config},
                        {"view", r.view},
                        {"width", r.width},
                        {"height", r.height},
                        {"frame_ms", r.frame_ms},
                        {"build_ms", r.build_ms},
                        {"pixel_ms", r.pixel_ms},
                        {"single_frame_ms", r.single_frame_ms},
                        {"frame_ratio", r.frame_ms / r.single_frame_ms}});
  j["multiple_scattering"] = multiple;
  return j.dump(2) + "\n";
}

std::string frames_markdown(const FrameBench& b) {
  std::string s;
  char line[512];
  std::snprintf(line, sizeof line,
                "Measured %s with `skylut bench --frames%s` (Vulkan: %s; tables: %s; GPU timestamps, median of %d "
                "dispatches per pass; errors: sky radiance without the sun disc against the reference on a fixed "
                "grid of pixels, sun up).\n\n",
                b.date_utc.c_str(), b.quick ? " --quick" : "", b.vulkan_device.c_str(), b.tables.c_str(),
                b.repetitions);
  s += line;
  s += "| size | view | method | config | frame ms | build ms | pixel ms | median | p99 | max |\n";
  s += "|---|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const FrameRow& r : b.rows) {
    std::snprintf(line, sizeof line, "| %dx%d | %s | %s | %s | %.2f | %.3f | %.2f | %.3f %% | %.3f %% | %.3f %% |\n",
                  r.width, r.height, r.view.c_str(), r.method.c_str(), r.config.c_str(), r.frame_ms, r.build_ms,
                  r.pixel_ms, 100 * r.rel_err_median, 100 * r.rel_err_p99, 100 * r.rel_err_max);
    s += line;
  }
  const std::vector<TargetCheck> checks = target_checks(b);
  if (!checks.empty()) {
    s += "\nTargets at the largest size (sky-view at refinement " + std::to_string(render::kDefaultSkyViewRefinement) +
         "; ratios within this run):\n\n";
    s += "| view | sky-view / ray-march frame (<= 0.1) | sky-view / tables frame (<= 0.2) | sky-view p99 (<= 1 %) | "
         "ray-march p99 / sky-view p99 (>= 10) |\n|---|---:|---:|---:|---:|\n";
    for (const TargetCheck& t : checks) {
      std::snprintf(line, sizeof line, "| %s | %.3f | %.3f | %.3f %% | %.1f |\n", t.view.c_str(), t.vs_raymarch,
                    t.vs_lut, 100 * t.p99, t.raymarch_p99_ratio);
      s += line;
    }
  }
  if (!b.multiple_scattering.empty()) {
    s += "\nWith the multiple component (tables baked with `--multiple-scattering approx`; the runtime's cost is "
         "the same for `orders`): each path's frame beside the same path's on the default tables, in this run:\n\n";
    s += "| size | view | method | config | frame ms | build ms | pixel ms | default tables' frame ms | ratio |\n";
    s += "|---|---|---|---|---:|---:|---:|---:|---:|\n";
    for (const MultipleScatteringFrameRow& r : b.multiple_scattering) {
      std::snprintf(line, sizeof line, "| %dx%d | %s | %s | %s | %.2f | %.3f | %.2f | %.2f | %.2f |\n", r.width,
                    r.height, r.view.c_str(), r.method.c_str(), r.config.c_str(), r.frame_ms, r.build_ms, r.pixel_ms,
                    r.single_frame_ms, r.frame_ms / r.single_frame_ms);
      s += line;
    }
  }
  return s;
}

}  // namespace skylut::bench
