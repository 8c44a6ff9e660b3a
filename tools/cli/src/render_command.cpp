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
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "bake_progress.hpp"
#include "option_range.hpp"
#include "skylut/cli/cli_commands.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/runtime_cpp/skyview.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/render/image_output.hpp"
#include "skylut/atmosphere/number_text.hpp"
#include "skylut/scene_profiles/option_text.hpp"
#include "skylut/cli/progress_reporter.hpp"
#include "skylut/render/raymarch_limits.hpp"
#include "skylut/render/render_sky.hpp"
#include "skylut/version.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::cli {
namespace {

namespace fs = std::filesystem;
using render::Projection;

constexpr int kMaxSteps = 4096;     // per ray-march axis: beyond this lavapipe takes minutes
// render::validate_camera's largest camera altitude (camera_rays.cpp), checked here first so
// the message reads like every other range error; validate_camera still has the last word.
constexpr double kMaxCameraAltitudeM = 1e9;
constexpr double kMaxExposureEv = 64.0;
constexpr int kMaxRepeat = 1000;

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// "16x8" -> {16, 8}, each in [1, kMaxSteps], within the ray-march's loop-pass bound
// (skylut/render/raymarch_limits.hpp).
std::pair<int, int> parse_steps(const std::string& text) {
  const std::string shape = "VIEWxLIGHT (two integers from 1 to " + std::to_string(kMaxSteps) + " joined by 'x', e.g. 16x8)";
  std::vector<int> v;
  try {
    v = scene_profiles::parse_size("--steps", text, 2, shape);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  for (int k = 0; k < 2; ++k)
    if (v[k] < 1 || v[k] > kMaxSteps)
      reject_value("--steps", text, std::string(k == 0 ? "VIEW " : "LIGHT ") + std::to_string(v[k]) +
                                        " must be in [1, " + std::to_string(kMaxSteps) + "]");
  if (const std::string why = render::raymarch_steps_problem(v[0], v[1]); !why.empty())
    reject_value("--steps", text, why);
  return {v[0], v[1]};
}

// Everything the options say, checked; nothing has been read or opened yet.
struct Plan {
  render::Camera camera;
  render::Sun sun;
  render::QueryOptions gpu;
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
  require_in("--width", o.width, 1, render::kMaxImageSizePx);
  require_in("--height", o.height, 1, render::kMaxImageSizePx);
  require_in("--camera-altitude", p.camera.altitude_m, 0.0, kMaxCameraAltitudeM);
  require_in("--view-zenith", p.camera.view_zenith_deg, 0.0, 180.0);
  require_in("--view-azimuth", p.camera.view_azimuth_deg, -360.0, 360.0);
  // 180 deg of perspective would put the image edges at infinity on the image plane.
  if (fisheye) require_in_open("--fov", p.camera.fov_deg, 0.0, 360.0, true);
  else require_in_open("--fov", p.camera.fov_deg, 0.0, 180.0);
  require_in("--sun-zenith", p.sun.zenith_deg, 0.0, 180.0);
  require_in("--sun-azimuth", p.sun.azimuth_deg, -360.0, 360.0);
  try {
    render::validate_camera(p.camera);
    render::validate_sun(p.sun);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }

  if (o.skyview_refinement && o.method != "skyview")
    throw InputError("--skyview-refinement applies to --method skyview only (given with --method " + o.method + ")");
  if (o.method == "lut") {
    if (o.steps) throw InputError("--steps applies to --method raymarch only (given with --method lut)");
    const std::string f = o.filtering.value_or("hardware");
    if (f == "hardware") p.gpu.method = render::Method::lut;
    else if (f == "manual") p.gpu.method = render::Method::lut_manual;
    else throw InputError("--filtering = " + quoted(f) + "; allowed: hardware, manual");
  } else if (o.method == "raymarch") {
    if (o.filtering) throw InputError("--filtering applies to --method lut only (given with --method raymarch)");
    p.gpu.method = render::Method::raymarch;
    const auto [view, light] = parse_steps(o.steps.value_or("16x8"));
    p.gpu.view_steps = view;
    p.gpu.light_steps = light;
  } else if (o.method == "skyview") {
    if (o.steps) throw InputError("--steps applies to --method raymarch only (given with --method skyview)");
    if (o.filtering) throw InputError("--filtering applies to --method lut only (given with --method skyview)");
    p.gpu.method = render::Method::skyview;
    p.gpu.skyview_refinement = o.skyview_refinement.value_or(render::kDefaultSkyViewRefinement);
    require_in("--skyview-refinement", p.gpu.skyview_refinement, 1, runtime_cpp::kMaxSkyViewRefinement);
  } else {
    throw InputError("--method = " + quoted(o.method) + "; allowed: lut, raymarch, skyview");
  }
  p.gpu.sun_disc = !o.no_sun_disc;
  p.gpu.radiance_only = true;
  require_in("--repeat", o.repeat, 1, kMaxRepeat);
  p.gpu.repetitions = o.repeat;

  require_in("--exposure", o.exposure_ev, -kMaxExposureEv, kMaxExposureEv);
  if (o.channel == "r") p.channel = 0;
  else if (o.channel == "g") p.channel = 1;
  else if (o.channel == "b") p.channel = 2;
  else if (o.channel != "all") throw InputError("--channel = " + quoted(o.channel) + "; allowed: r, g, b, all");
  p.channel_name = o.channel;
  require_in("--tolerance", o.tolerance, kMinTolerance, kMaxTolerance);
  require_in("--threads", o.threads, 0, reference::max_batch_threads());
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

// The tables clamp a camera altitude or a sun outside the scattering table's domain (a scene
// profile's ranges, docs/profiles.md): one warning line each, as `eval --lut` notes in
// lut_note. A camera above the atmosphere is looked up where its rays enter the top (the
// sampler's "outside the table" rule), so its altitude counts as the top's and its sun,
// which differs per ray there, is not checked.
void warn_outside_domain(const Plan& p, const lut_formats::Manifest& m, double thickness_m, std::ostream& err) {
  for (const lut_formats::ManifestEntry& e : m.tables) {
    if (e.kind != lut_formats::TableKind::scattering) continue;
    const lut_formats::TableMetadata& t = e.meta;
    const double h = std::min(p.camera.altitude_m, thickness_m);
    if (h < t.altitude_min_m || h > t.altitude_top_m())
      err << "skylut: warning: --camera-altitude " << atmosphere::number_text(p.camera.altitude_m)
          << " lies outside the scattering table's domain [" << atmosphere::number_text(t.altitude_min_m) << ", "
          << atmosphere::number_text(t.altitude_top_m()) << "] m: the tables clamp the altitude there\n";
    if (p.camera.altitude_m <= thickness_m &&
        (p.sun.zenith_deg < t.sun_zenith_min_deg || p.sun.zenith_deg > t.sun_zenith_max_deg))
      err << "skylut: warning: --sun-zenith " << atmosphere::number_text(p.sun.zenith_deg)
          << " lies outside the scattering table's domain [" << atmosphere::number_text(t.sun_zenith_min_deg) << ", "
          << atmosphere::number_text(t.sun_zenith_max_deg) << "] deg: the tables clamp the sun there\n";
    break;  // the scattering files (one per component) share one domain: warn once
  }
}

// Camera, sun and method as EXR header attributes (docs/cli.md).
std::vector<render::Attribute> attributes(const Plan& p, const std::string& atmosphere_name,
                                          const runtime_cpp::SkylutParamsBlock& params, const std::string& image,
                                          const std::string& unit) {
  std::vector<render::Attribute> a = {
      {"skylut:image", image},
      {"skylut:unit", unit},
      {"skylut:generator_version", std::string(kVersion)},
      {"skylut:atmosphere", atmosphere_name},
      {"skylut:method", std::string(render::to_string(p.gpu.method))},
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
  if (p.gpu.method == render::Method::raymarch) {
    a.push_back({"skylut:view_steps", p.gpu.view_steps});
    a.push_back({"skylut:light_steps", p.gpu.light_steps});
  }
  return a;
}

nlohmann::ordered_json rgb(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

// --ground-albedo: "atmosphere" or three numbers in [0, 1] joined by commas.
atmosphere::Rgb ground_albedo_of(const std::string& text, const atmosphere::Atmosphere& atmosphere) {
  if (text == "atmosphere") return atmosphere.ground_albedo;
  const std::string rejected = "--ground-albedo = '" + text + "' is not R,G,B (three numbers in [0, 1]) or atmosphere";
  atmosphere::Rgb out{};
  std::size_t begin = 0;
  for (int c = 0; c < 3; ++c) {
    const std::size_t end = text.find(',', begin);
    if ((c < 2) != (end != std::string::npos)) throw InputError(rejected);
    const std::string part = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    try {
      std::size_t used = 0;
      out[c] = std::stod(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::logic_error&) {
      throw InputError(rejected + ": '" + part + "' is not a number");
    }
    if (!(out[c] >= 0.0 && out[c] <= 1.0)) throw InputError(rejected + ": " + part + " is outside [0, 1]");
    begin = end + 1;
  }
  return out;
}

}  // namespace

void run_render(const RenderOptions& o, std::ostream& out, std::ostream& err) {
  const Plan p = plan_of(o);
  ProgressReporter reporter(err, "render: ", !o.quiet);
  auto say = [&](const std::string& line) { reporter.line(line); };

  // The atmosphere (and the tables) are input: read and validate them before any device.
  const bool from_dir = !o.lut_dir.empty();
  std::optional<runtime_cpp::EngineTables> tables;
  atmosphere::Atmosphere atmosphere;
  if (from_dir) {
    tables = runtime_cpp::load_engine_tables(o.lut_dir);
    const auto m = lut_formats::read_manifest(o.lut_dir);
    atmosphere = atmosphere::parse_atmosphere_json(m.atmosphere_json, (o.lut_dir / lut_formats::kManifestFile).string());
    if (p.gpu.method != render::Method::raymarch && (!tables->transmittance || (!tables->scattering_rayleigh && !tables->scattering_mie)))
      throw InputError("--lut = " + quoted(o.lut_dir.string()) +
                       ": --method lut needs the transmittance and scattering tables; this directory lacks one "
                       "(bake both, or use --method raymarch)");
    if (p.gpu.method != render::Method::raymarch) warn_outside_domain(p, m, atmosphere.thickness_m(), err);
  } else {
    atmosphere = load_atmosphere(o.atmosphere);
  }
  const std::optional<atmosphere::Rgb> ground_albedo =
      o.ground_albedo ? std::optional(ground_albedo_of(*o.ground_albedo, atmosphere)) : std::nullopt;
  if (ground_albedo && p.gpu.method == render::Method::raymarch && !from_dir)
    throw InputError("--ground-albedo lights the ground from the tables' sky: give --lut DIR, or a method "
                     "that bakes them (--method lut)");
  // The tables on the CPU for the lit ground (its sun and sky light): from DIR, or the bake's.
  std::optional<runtime_cpp::CpuSampler> ground_sampler;
  if (ground_albedo && from_dir) {
    ground_sampler = runtime_cpp::CpuSampler::load(o.lut_dir);
    if (!ground_sampler->has_transmittance() || !ground_sampler->has_scattering())
      throw InputError("--ground-albedo needs the transmittance and scattering tables; " + quoted(o.lut_dir.string()) +
                       " lacks one");
  }

  std::optional<vulkan::ComputeContext> context;
  try {
    context.emplace(vulkan::ComputeContext::create());
  } catch (const vulkan::VulkanUnavailable& e) {
    throw std::runtime_error(std::string("no Vulkan device: ") + e.what() +
                             " (lavapipe: install mesa-vulkan-drivers; VK_DRIVER_FILES selects a driver)");
  }
  say("Vulkan device " + context->device_name());

  std::optional<double> bake_s;
  if (!tables) {
    if (p.gpu.method == render::Method::raymarch) {
      tables = runtime_cpp::make_engine_tables(atmosphere, std::nullopt, std::nullopt);
    } else {
      say("baking the tables in memory (OpenCL, default sizes)");
      const generator::OpenClGenerator generator;
      const generator::BakedTables baked = generator.bake(atmosphere, generator::BakeOptions{}, bake_progress(reporter, generator::BakeOptions{}, "bake "));
      reporter.restart();
      for (const auto& w : baked.timing.warnings) err << "skylut: warning: " << w << '\n';
      bake_s = baked.timing.wall_s;
      tables = runtime_cpp::make_engine_tables(atmosphere, baked.transmittance, baked.scattering);
      if (ground_albedo) ground_sampler.emplace(atmosphere, baked.transmittance, baked.scattering);
    }
  }
  std::optional<render::GroundLight> ground;
  if (ground_albedo) {
    say("sky light on the ground (" + std::to_string(runtime_cpp::kGroundSkySamples) + " sun cosines, CPU)");
    ground.emplace();
    ground->albedo = *ground_albedo;
    ground->sampler = &*ground_sampler;
    ground->sky_mu_s_lo = runtime_cpp::kGroundSkyMuLo;
    ground->sky = runtime_cpp::ground_sky_irradiance(*ground_sampler, ground->sky_mu_s_lo, runtime_cpp::kGroundSkySamples);
  }
  const runtime_cpp::SkylutParamsBlock params = tables->params;

  render::GpuSky sky(*context, std::move(*tables));
  render::RenderedSky rendered =
      render::render_sky(sky, p.camera, p.sun, p.gpu, o.compare, ground ? &*ground : nullptr);
  const double pixels = static_cast<double>(rendered.rays.size());
  {
    char line[256];
    if (rendered.has_gpu_time && p.gpu.method == render::Method::skyview)
      std::snprintf(line, sizeof line,
                    "skyview: %d x %d texture built in %.3f ms, %zu rays in %.3f ms of GPU time (%.1f ns per pixel)",
                    rendered.skyview_size.width(), rendered.skyview_size.height(), rendered.build_gpu_ms,
                    rendered.rays.size(), rendered.gpu_ms, rendered.gpu_ms * 1e6 / pixels);
    else if (rendered.has_gpu_time)
      std::snprintf(line, sizeof line, "%s: %zu rays in %.3f ms of GPU time (%.1f ns per pixel)",
                    render::to_string(p.gpu.method), rendered.rays.size(), rendered.gpu_ms,
                    rendered.gpu_ms * 1e6 / pixels);
    else
      std::snprintf(line, sizeof line, "%s: %zu rays (the device has no timestamps)", render::to_string(p.gpu.method),
                    rendered.rays.size());
    say(line);
  }

  // A NaN or Inf pixel is never written with exit 0: the validated atmosphere keeps every
  // float32 product finite, so one here is a failure of the computation, reported as such.
  std::size_t non_finite = 0;
  int first_x = -1, first_y = -1;
  for (int y = 0; y < rendered.image.height; ++y)
    for (int x = 0; x < rendered.image.width; ++x)
      for (int c = 0; c < rendered.image.channels; ++c)
        if (!std::isfinite(rendered.image.at(x, y)[c])) {
          if (non_finite++ == 0) first_x = x, first_y = y;
          break;
        }
  if (non_finite > 0)
    throw std::runtime_error(std::to_string(non_finite) + " of " +
                             std::to_string(static_cast<long long>(rendered.image.width) * rendered.image.height) +
                             " pixels are NaN or Inf (first at pixel (" + std::to_string(first_x) + ", " +
                             std::to_string(first_y) + ")); no image written");

  std::optional<render::Comparison> comparison;
  double reference_s = 0.0;
  std::string summary;  // the --compare statistics, printed once the files are in place
  if (o.compare) {
    const reference::ReferenceIntegrator reference(atmosphere, reference::ReferenceOptions{o.tolerance});
    std::function<void(std::size_t, std::size_t)> progress;
    if (!o.quiet)
      progress = [&reporter](std::size_t done, std::size_t total) { reporter.items(done, total, "reference"); };
    const auto t0 = std::chrono::steady_clock::now();
    // Against the components the tables hold (a profile may leave one out; the ray-march has both).
    const bool tables_used = p.gpu.method != render::Method::raymarch;
    const bool with_rayleigh = !tables_used || tables->params.scattering_has_rayleigh > 0.5f;
    const bool with_mie = !tables_used || tables->params.scattering_has_mie > 0.5f;
    comparison = render::compare_with_reference(reference, p.camera, p.sun, rendered, o.threads, progress,
                                                with_rayleigh, with_mie);
    reference_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    reporter.finish();
    char line[256];
    const reference::Geometry& g = comparison->max_at.geometry;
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
  j["method"] = render::to_string(p.gpu.method);
  if (p.gpu.method == render::Method::raymarch) {
    j["view_steps"] = p.gpu.view_steps;
    j["light_steps"] = p.gpu.light_steps;
  }
  if (p.gpu.method == render::Method::skyview) {
    j["skyview_refinement"] = p.gpu.skyview_refinement;
    j["skyview_width"] = rendered.skyview_size.width();
    j["skyview_height"] = rendered.skyview_size.height();
  }
  j["projection"] = render::to_string(p.camera.projection);
  j["width"] = p.camera.width_px;
  j["height"] = p.camera.height_px;
  j["pixels"] = rendered.rays.size();
  j["repeat"] = p.gpu.repetitions;
  if (rendered.has_gpu_time) {
    j["gpu_ms"] = rendered.gpu_ms;
    j["ns_per_pixel"] = rendered.gpu_ms * 1e6 / pixels;
    // skyview: gpu_ms is the per-pixel pass; the frame costs the build on top.
    if (p.gpu.method == render::Method::skyview) j["build_gpu_ms"] = rendered.build_gpu_ms;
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
