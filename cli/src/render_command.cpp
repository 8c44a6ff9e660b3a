// `skylut render`: an image of the sky through the GLSL runtime on Vulkan (tables or
// ray-march), optionally compared pixel by pixel with the double reference. Every option is
// validated before any work; every output file appears together with the others or not at
// all (docs/cli.md "skylut render").
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "skylut/cli_commands.hpp"
#include "skylut/engine_tables.hpp"
#include "skylut/generator.hpp"
#include "skylut/gpu_sky.hpp"
#include "skylut/image_output.hpp"
#include "skylut/raymarch_limits.hpp"
#include "skylut/render_sky.hpp"
#include "skylut/version.hpp"
#include "skylut/vulkan_compute.hpp"

namespace skylut::cli {
namespace {

namespace fs = std::filesystem;
using render::Projection;

constexpr int kMaxSteps = 4096;     // per ray-march axis: beyond this lavapipe takes minutes
constexpr double kMaxExposureEv = 64.0;
constexpr int kMaxRepeat = 1000;

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// "16x8" -> {16, 8}, each in [1, kMaxSteps], within the ray-march's loop-pass bound
// (skylut/raymarch_limits.hpp).
std::pair<int, int> parse_steps(const std::string& text) {
  const std::string expected = "; expected VIEWxLIGHT, two integers from 1 to " + std::to_string(kMaxSteps) +
                               " joined by 'x', e.g. 16x8";
  const auto x = text.find('x');
  if (x == std::string::npos || text.find('x', x + 1) != std::string::npos)
    throw InputError("--steps = " + quoted(text) + expected);
  int v[2];
  const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
  for (int k = 0; k < 2; ++k) {
    try {
      std::size_t used = 0;
      v[k] = std::stoi(parts[k], &used);
      if (used != parts[k].size() || parts[k].empty()) throw std::invalid_argument(parts[k]);
    } catch (const std::exception&) {
      throw InputError("--steps = " + quoted(text) + ": " + quoted(parts[k]) + " is not an integer" + expected);
    }
    if (v[k] < 1 || v[k] > kMaxSteps)
      throw InputError("--steps = " + quoted(text) + ": " + std::to_string(v[k]) + " is out of range" + expected);
  }
  if (const std::string why = gpu::raymarch_steps_problem(v[0], v[1]); !why.empty())
    throw InputError("--steps = " + quoted(text) + ": " + why);
  return {v[0], v[1]};
}

// Everything the options say, checked; nothing has been read or opened yet.
struct Plan {
  render::Camera camera;
  render::Sun sun;
  gpu::QueryOptions gpu;
  bool exr = false;              // --out format
  int channel = -1;              // 0, 1, 2, or -1 for all
  std::string channel_name = "all";
  fs::path error_png, error_exr;  // with --compare
};

Plan plan_of(const RenderOptions& o) {
  Plan p;
  const int sources = (!o.lut_dir.empty() ? 1 : 0) + (!o.atmosphere.preset.empty() ? 1 : 0) +
                      (!o.atmosphere.file.empty() ? 1 : 0);
  if (sources != 1)
    throw InputError(sources == 0 ? "no sky given: use --lut DIR (a baked directory), --preset NAME (see `skylut "
                                    "presets`) or --atmosphere FILE"
                                  : "give exactly one of --lut, --preset and --atmosphere");

  if (o.out.empty()) throw InputError("--out FILE.png|FILE.exr is required");
  const std::string ext = lower(o.out.extension().string());
  if (ext != ".png" && ext != ".exr")
    throw InputError("--out = " + quoted(o.out.string()) + ": unknown file type " +
                     quoted(o.out.extension().string()) + "; allowed: .png (tone-mapped sRGB), .exr (linear radiance)");
  p.exr = ext == ".exr";
  const fs::path dir = o.out.parent_path().empty() ? fs::path(".") : o.out.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError("--out = " + quoted(o.out.string()) + ": the directory " + quoted(dir.string()) +
                     " does not exist");
  if (fs::is_directory(o.out, ec)) throw InputError("--out = " + quoted(o.out.string()) + " is a directory");

  if (o.projection == "perspective") p.camera.projection = Projection::perspective;
  else if (o.projection == "fisheye") p.camera.projection = Projection::fisheye;
  else throw InputError("--projection = " + quoted(o.projection) + "; allowed: perspective, fisheye");
  const bool fisheye = p.camera.projection == Projection::fisheye;
  p.camera.width_px = o.width;
  p.camera.height_px = o.height;
  if (!o.camera_altitude_m) throw InputError("--camera-altitude M is required");
  p.camera.altitude_m = *o.camera_altitude_m;
  p.camera.view_zenith_deg = o.view_zenith_deg.value_or(fisheye ? 0.0 : 90.0);
  p.camera.view_azimuth_deg = o.view_azimuth_deg.value_or(0.0);
  p.camera.fov_deg = o.fov_deg.value_or(fisheye ? 180.0 : 90.0);
  if (!o.sun_zenith_deg) throw InputError("--sun-zenith DEG is required");
  p.sun.zenith_deg = *o.sun_zenith_deg;
  p.sun.azimuth_deg = o.sun_azimuth_deg;
  try {
    render::validate_camera(p.camera);
    render::validate_sun(p.sun);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }

  if (o.method == "lut") {
    if (o.steps) throw InputError("--steps applies to --method raymarch only (given with --method lut)");
    const std::string f = o.filtering.value_or("hardware");
    if (f == "hardware") p.gpu.method = gpu::Method::lut;
    else if (f == "manual") p.gpu.method = gpu::Method::lut_manual;
    else throw InputError("--filtering = " + quoted(f) + "; allowed: hardware, manual");
  } else if (o.method == "raymarch") {
    if (o.filtering) throw InputError("--filtering applies to --method lut only (given with --method raymarch)");
    p.gpu.method = gpu::Method::raymarch;
    const auto [view, light] = parse_steps(o.steps.value_or("16x8"));
    p.gpu.view_steps = view;
    p.gpu.light_steps = light;
  } else {
    throw InputError("--method = " + quoted(o.method) + "; allowed: lut, raymarch");
  }
  p.gpu.sun_disc = !o.no_sun_disc;
  p.gpu.radiance_only = true;
  if (o.repeat < 1 || o.repeat > kMaxRepeat)
    throw InputError("--repeat = " + std::to_string(o.repeat) + " is out of range; allowed: 1 to " +
                     std::to_string(kMaxRepeat));
  p.gpu.repetitions = o.repeat;

  if (!(std::abs(o.exposure_ev) <= kMaxExposureEv)) {
    std::ostringstream msg;
    msg << "--exposure = " << o.exposure_ev << " is out of range; allowed: [-" << kMaxExposureEv << ", "
        << kMaxExposureEv << "] EV";
    throw InputError(msg.str());
  }
  if (o.channel == "r") p.channel = 0;
  else if (o.channel == "g") p.channel = 1;
  else if (o.channel == "b") p.channel = 2;
  else if (o.channel != "all") throw InputError("--channel = " + quoted(o.channel) + "; allowed: r, g, b, all");
  p.channel_name = o.channel;
  if (!(o.tolerance >= 1e-12 && o.tolerance <= 0.1)) {
    std::ostringstream msg;
    msg << "--tolerance = " << o.tolerance << " is out of range; allowed: [1e-12, 0.1]";
    throw InputError(msg.str());
  }
  if (o.compare) {
    const fs::path stem = o.out.parent_path() / o.out.stem();
    p.error_png = stem.string() + "_error.png";
    p.error_exr = stem.string() + "_error.exr";
    if (p.error_png == o.out || p.error_exr == o.out)
      throw InputError("--out = " + quoted(o.out.string()) + " is the name of the --compare error image; choose another");
    // Every output must be renamable into place: a directory in the way would fail the last
    // rename after the first had replaced its file.
    for (const fs::path& f : {p.error_png, p.error_exr})
      if (fs::is_directory(f, ec))
        throw InputError("--compare writes " + quoted(f.string()) + ", which is a directory; remove it or choose "
                         "another --out");
  }
  return p;
}

// Camera, sun and method as EXR header attributes (docs/cli.md).
std::vector<render::Attribute> attributes(const Plan& p, const std::string& atmosphere_name,
                                          const lut::SkylutParamsBlock& params, const std::string& image,
                                          const std::string& unit) {
  std::vector<render::Attribute> a = {
      {"skylut:image", image},
      {"skylut:unit", unit},
      {"skylut:generator_version", std::string(kVersion)},
      {"skylut:atmosphere", atmosphere_name},
      {"skylut:method", std::string(gpu::to_string(p.gpu.method))},
      {"skylut:projection", std::string(render::to_string(p.camera.projection))},
      {"skylut:camera_altitude_m", p.camera.altitude_m},
      {"skylut:view_zenith_deg", p.camera.view_zenith_deg},
      {"skylut:view_azimuth_deg", p.camera.view_azimuth_deg},
      {"skylut:fov_deg", p.camera.fov_deg},
      {"skylut:sun_zenith_deg", p.sun.zenith_deg},
      {"skylut:sun_azimuth_deg", p.sun.azimuth_deg},
      {"skylut:sun_disc", p.gpu.sun_disc ? 1 : 0},
      {"skylut:channel", p.channel_name},
      {"skylut:frame", std::string("x = azimuth 0 (north), y = azimuth 90 (east), z = local zenith; image up = "
                                   "towards the zenith")},
      {"skylut:solar_irradiance_r", static_cast<double>(params.solar_irradiance[0])},
      {"skylut:solar_irradiance_g", static_cast<double>(params.solar_irradiance[1])},
      {"skylut:solar_irradiance_b", static_cast<double>(params.solar_irradiance[2])},
  };
  if (p.gpu.method == gpu::Method::raymarch) {
    a.push_back({"skylut:view_steps", p.gpu.view_steps});
    a.push_back({"skylut:light_steps", p.gpu.light_steps});
  }
  return a;
}

nlohmann::ordered_json rgb(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

void run_render(const RenderOptions& o, std::ostream& out, std::ostream& err) {
  const Plan p = plan_of(o);
  auto say = [&](const std::string& line) {
    if (!o.quiet) err << "render: " << line << '\n' << std::flush;
  };

  // The atmosphere (and the tables) are input: read and validate them before any device.
  const bool from_dir = !o.lut_dir.empty();
  std::optional<lut::EngineTables> tables;
  Atmosphere atmosphere;
  if (from_dir) {
    tables = lut::load_engine_tables(o.lut_dir);
    const auto m = lut::read_manifest(o.lut_dir);
    atmosphere = parse_atmosphere_json(m.atmosphere_json, (o.lut_dir / lut::kManifestFile).string());
    if (p.gpu.method != gpu::Method::raymarch && (!tables->transmittance || (!tables->scattering_rayleigh && !tables->scattering_mie)))
      throw InputError("--lut = " + quoted(o.lut_dir.string()) +
                       ": --method lut needs the transmittance and scattering tables; this directory lacks one "
                       "(bake both, or use --method raymarch)");
  } else {
    atmosphere = load_atmosphere(o.atmosphere);
  }

  std::optional<vk::ComputeContext> context;
  try {
    context.emplace(vk::ComputeContext::create());
  } catch (const vk::VulkanUnavailable& e) {
    throw std::runtime_error(std::string("no Vulkan device: ") + e.what() +
                             " (lavapipe: install mesa-vulkan-drivers; VK_DRIVER_FILES selects a driver)");
  }
  say("Vulkan device " + context->device_name());

  std::optional<double> bake_s;
  if (!tables) {
    if (p.gpu.method == gpu::Method::raymarch) {
      tables = lut::make_engine_tables(atmosphere, std::nullopt, std::nullopt);
    } else {
      say("baking the tables in memory (OpenCL, default sizes)");
      BakeProgress progress;
      if (!o.quiet)
        progress = [&err](const std::string& stage, double fraction) {
          char line[96];
          std::snprintf(line, sizeof line, "render: bake %s %3.0f %%\n", stage.c_str(), 100.0 * fraction);
          err << line << std::flush;
        };
      const OpenClGenerator generator;
      const BakedTables baked = generator.bake(atmosphere, BakeOptions{}, progress);
      for (const auto& w : baked.timing.warnings) err << "skylut: warning: " << w << '\n';
      bake_s = baked.timing.wall_s;
      tables = lut::make_engine_tables(atmosphere, baked.transmittance, baked.scattering);
    }
  }
  const lut::SkylutParamsBlock params = tables->params;

  gpu::GpuSky sky(*context, std::move(*tables));
  render::RenderedSky rendered = render::render_sky(sky, p.camera, p.sun, p.gpu, o.compare);
  const double pixels = static_cast<double>(rendered.rays.size());
  {
    char line[256];
    if (rendered.has_gpu_time)
      std::snprintf(line, sizeof line, "%s: %zu rays in %.3f ms of GPU time (%.1f ns per pixel)",
                    gpu::to_string(p.gpu.method), rendered.rays.size(), rendered.gpu_ms,
                    rendered.gpu_ms * 1e6 / pixels);
    else
      std::snprintf(line, sizeof line, "%s: %zu rays (the device has no timestamps)", gpu::to_string(p.gpu.method),
                    rendered.rays.size());
    say(line);
  }

  std::optional<render::Comparison> comparison;
  double reference_s = 0.0;
  std::string summary;  // the --compare statistics, printed once the files are in place
  if (o.compare) {
    const ReferenceIntegrator reference(atmosphere, ReferenceOptions{o.tolerance});
    std::function<void(std::size_t, std::size_t)> progress;
    if (!o.quiet)
      progress = [&err](std::size_t done, std::size_t total) {
        err << "render: reference " << done << "/" << total << '\n' << std::flush;
      };
    const auto t0 = std::chrono::steady_clock::now();
    // Against the components the tables hold (a profile may leave one out; the ray-march has both).
    const bool tables_used = p.gpu.method != gpu::Method::raymarch;
    const bool with_rayleigh = !tables_used || tables->params.scattering_has_rayleigh > 0.5f;
    const bool with_mie = !tables_used || tables->params.scattering_has_mie > 0.5f;
    comparison = render::compare_with_reference(reference, p.camera, p.sun, rendered, o.threads, progress,
                                                with_rayleigh, with_mie);
    reference_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char line[256];
    const Geometry& g = comparison->max_at.geometry;
    std::snprintf(line, sizeof line,
                  "relative error against the reference (%zu pixels): median %.3g, p99 %.3g, max %.3g at pixel "
                  "(%d, %d): altitude %.1f m, view zenith %.3f deg, sun zenith %.3f deg, azimuth from the sun "
                  "%.3f deg",
                  comparison->count, comparison->median, comparison->p99, comparison->max, comparison->max_at.x_px,
                  comparison->max_at.y_px, g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg);
    summary = line;
  }

  // The image as displayed: the chosen channel alone, the others zero (the comparison is done).
  render::FloatImage& image = rendered.image;
  if (p.channel >= 0)
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        for (int c = 0; c < 3; ++c)
          if (c != p.channel) image.at(x, y)[c] = 0.0f;
  const double mean_irradiance =
      (params.solar_irradiance[0] + params.solar_irradiance[1] + params.solar_irradiance[2]) / 3.0;
  const double scale = render::kExposureScale * std::exp2(o.exposure_ev) / mean_irradiance;

  render::StagedFiles files;
  const std::string atmosphere_name = atmosphere.name;
  if (p.exr)
    render::write_exr(files.stage(o.out), image, {"R", "G", "B", "A"},
                      attributes(p, atmosphere_name, params, "sky radiance",
                                 "the atmosphere's solar irradiance unit per sr"));
  else
    render::write_png(files.stage(o.out), render::tone_map(image, scale));
  if (comparison) {
    render::write_png(files.stage(p.error_png), render::error_map(comparison->error));
    auto a = attributes(p, atmosphere_name, params,
                        "relative error against the reference: max over channels of |rendered - reference| / "
                        "max(reference, 1e-4 x noon zenith radiance), sky without the sun disc; A = 1 where "
                        "measured",
                        "dimensionless");
    a.push_back({"skylut:reference_tolerance", o.tolerance});
    render::write_exr(files.stage(p.error_exr), comparison->error, {"Y", "A"}, a);
  }
  files.commit();
  say("wrote " + o.out.string() + (comparison ? ", " + p.error_png.string() + ", " + p.error_exr.string() : ""));

  // stdout only after every file is in place: a failed render prints nothing there.
  if (!o.json) {
    if (!summary.empty()) out << summary << '\n';
    return;
  }
  nlohmann::ordered_json j;
  j["out"] = o.out.string();
  j["device"] = context->device_name();
  j["driver"] = context->driver_info();
  j["method"] = gpu::to_string(p.gpu.method);
  if (p.gpu.method == gpu::Method::raymarch) {
    j["view_steps"] = p.gpu.view_steps;
    j["light_steps"] = p.gpu.light_steps;
  }
  j["projection"] = render::to_string(p.camera.projection);
  j["width"] = p.camera.width_px;
  j["height"] = p.camera.height_px;
  j["pixels"] = rendered.rays.size();
  j["repeat"] = p.gpu.repetitions;
  if (rendered.has_gpu_time) {
    j["gpu_ms"] = rendered.gpu_ms;
    j["ns_per_pixel"] = rendered.gpu_ms * 1e6 / pixels;
  } else {
    j["gpu_ms"] = nullptr;
    j["ns_per_pixel"] = nullptr;
  }
  j["wall_ms"] = rendered.wall_ms;
  if (bake_s) j["bake_s"] = *bake_s;
  j["exposure_ev"] = o.exposure_ev;
  j["exposure_scale"] = scale;
  j["sun_disc"] = p.gpu.sun_disc;
  j["channel"] = p.channel_name;
  if (comparison) {
    const render::Comparison& c = *comparison;
    j["error_png"] = p.error_png.string();
    j["error_exr"] = p.error_exr.string();
    nlohmann::ordered_json s;
    s["count"] = c.count;
    s["median"] = c.median;
    s["p99"] = c.p99;
    s["max"] = c.max;
    s["max_at"] = {{"x_px", c.max_at.x_px},
                   {"y_px", c.max_at.y_px},
                   {"altitude_m", c.max_at.geometry.altitude_m},
                   {"view_zenith_deg", c.max_at.geometry.view_zenith_deg},
                   {"sun_zenith_deg", c.max_at.geometry.sun_zenith_deg},
                   {"azimuth_deg", c.max_at.geometry.azimuth_deg},
                   {"rendered", rgb(c.max_at.rendered)},
                   {"reference", rgb(c.max_at.reference)}};
    s["floor"] = rgb({render::kErrorFloorOfNoon * c.noon_radiance[0], render::kErrorFloorOfNoon * c.noon_radiance[1],
                      render::kErrorFloorOfNoon * c.noon_radiance[2]});
    s["reference_tolerance"] = o.tolerance;
    s["reference_max_error_estimate"] = c.reference_max_error_estimate;
    s["reference_s"] = reference_s;
    j["compare"] = s;
  }
  out << j.dump() << '\n';
}

}  // namespace skylut::cli
