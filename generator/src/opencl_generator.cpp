// OpenCL host side of the generator: device choice, program build, texel geometry upload,
// kernel launches (one altitude slice of the scattering table per launch, so progress can be
// reported), and conversion of the results into lut_formats::Table objects.
#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include <CL/opencl.hpp>

#include "gauss_legendre.hpp"
#include "kernel_args.hpp"
#include "multiple_orders.hpp"
#include "kernel_source.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"
#include "skylut/version.hpp"
#include "skylut_math/shared_math.hpp"

namespace skylut::generator {
namespace {
using namespace detail;  // kernel_args.hpp

constexpr int kNodesPerSegment = 8;
// The Hillaire 2020 table's quadrature per texel (skylut_multiple_scattering_approx): this many
// 8-node Gauss-Legendre segments of view zenith cosine below and above the horizon, this many
// azimuths over [0, pi], and this many geometric segments of 8 nodes along each direction
// (Hillaire 2020 uses 64 directions; 2 x 8 x 8 = 128 here).
constexpr int kMultipleScatteringMuSegments = 1;
constexpr int kMultipleScatteringAzimuths = 8;
constexpr int kMultipleScatteringSegments = 3;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct DeviceEntry {
  cl::Platform platform;
  cl::Device device;
  std::string label;  // "platform / device (type)"
};

std::vector<DeviceEntry> all_devices() {
  std::vector<DeviceEntry> out;
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    return out;  // CL_PLATFORM_NOT_FOUND_KHR from the ICD loader: no platform
  }
  for (auto& p : platforms) {
    std::vector<cl::Device> devices;
    try {
      p.getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;
    }
    for (auto& d : devices) {
      const auto type = d.getInfo<CL_DEVICE_TYPE>();
      const char* kind = (type & CL_DEVICE_TYPE_GPU) ? "GPU" : (type & CL_DEVICE_TYPE_CPU) ? "CPU" : "other";
      out.push_back({p, d,
                     p.getInfo<CL_PLATFORM_NAME>() + " / " + d.getInfo<CL_DEVICE_NAME>() + " (" +
                         kind + ")"});
    }
  }
  return out;
}

std::string cl_error(const cl::Error& e) {
  return std::string(e.what()) + " failed with OpenCL error " + std::to_string(e.err());
}

void require(bool ok, const std::string& option, const std::string& value,
             const std::string& allowed) {
  if (!ok) throw std::invalid_argument(option + " = " + value + " is out of range; allowed: " + allowed);
}

}  // namespace

const char* to_string(MultipleScattering method) {
  switch (method) {
    case MultipleScattering::approx: return "approx";
    case MultipleScattering::orders: return "orders";
    case MultipleScattering::none: break;
  }
  return "none";
}

std::optional<MultipleScattering> parse_multiple_scattering(const std::string& text) {
  for (MultipleScattering m : {MultipleScattering::none, MultipleScattering::approx, MultipleScattering::orders})
    if (text == to_string(m)) return m;
  return std::nullopt;
}

void validate_bake_options(const BakeOptions& o) {
  auto size = [](const char* name, int v, int lo) {
    require(v >= lo && v <= 16384, name, std::to_string(v), std::to_string(lo) + " <= n <= 16384");
  };
  size("--size-transmittance (mu)", o.transmittance_size_mu, 4);
  require(o.transmittance_size_mu % 2 == 0, "--size-transmittance (mu)",
          std::to_string(o.transmittance_size_mu), "an even number (two halves split at the horizon)");
  size("--size-transmittance (r)", o.transmittance_size_r, 2);
  size("--size-scattering (r)", o.scattering_size_r, 1);
  size("--size-scattering (mu)", o.scattering_size_mu, 4);
  require(o.scattering_size_mu % 2 == 0, "--size-scattering (mu)",
          std::to_string(o.scattering_size_mu), "an even number (two halves split at the horizon)");
  size("--size-scattering (mu_s)", o.scattering_size_mu_s, 1);
  size("--size-scattering (nu)", o.scattering_size_nu, 2);
  if (o.multiple_scattering != MultipleScattering::none && o.scattering && !o.rayleigh)
    throw std::invalid_argument(std::string("--multiple-scattering ") + to_string(o.multiple_scattering) +
                                ": the scattering table must hold the Rayleigh component (the "
                                "multiple scattering is stored in it); bake --components rayleigh,mie or "
                                "--multiple-scattering none");
  require(o.multiple_scattering_max_orders >= 2 && o.multiple_scattering_max_orders <= 64, "--max-orders",
          std::to_string(o.multiple_scattering_max_orders), "2 <= orders <= 64");
  char tolerance[32];
  std::snprintf(tolerance, sizeof tolerance, "%g", o.multiple_scattering_tolerance);
  require(o.multiple_scattering_tolerance >= 1e-9 && o.multiple_scattering_tolerance <= 0.1,
          "multiple-scattering tolerance (a fraction)", tolerance, "1e-9 to 0.1");
  size("multiple-scattering table (altitudes)", o.multiple_scattering_size_h, 2);
  size("multiple-scattering table (sun zenith cosines)", o.multiple_scattering_size_mu_s, 2);
  require(o.max_sun_zenith_deg > 90.0 && o.max_sun_zenith_deg < 180.0, "--max-sun-zenith",
          std::to_string(o.max_sun_zenith_deg), "90 < degrees < 180");
  for (auto [name, v] : {std::pair{"--transmittance-samples", o.transmittance_samples},
                         std::pair{"--samples", o.scattering_samples}})
    require(v >= kNodesPerSegment && v <= 8 * kNodesPerSegment * 3 && v % kNodesPerSegment == 0,
            name, std::to_string(v), "a multiple of 8 from 8 to 192");
  require(o.transmittance || o.scattering, "--tables", "(none)",
          "transmittance, scattering or both");
  require(o.rayleigh || o.mie, "--components", "(none)", "rayleigh, mie or both");
  const bool fixed_altitude = o.altitude_max_m >= 0.0 && o.altitude_min_m == o.altitude_max_m;
  require((o.scattering_size_r == 1) == fixed_altitude, "--size-scattering (r)",
          std::to_string(o.scattering_size_r),
          fixed_altitude ? "1 (the altitude is one value)" : ">= 2 (the altitude is a range)");
  const bool fixed_sun = o.sun_zenith_min_deg == o.sun_zenith_max_deg;
  require((o.scattering_size_mu_s == 1) == fixed_sun, "--size-scattering (mu_s)",
          std::to_string(o.scattering_size_mu_s),
          fixed_sun ? "1 (the sun zenith is one value)" : ">= 2 (the sun zenith is a range)");
  if (o.scattering) {
    const long long texels = 1LL * o.scattering_size_r * o.scattering_size_mu *
                             o.scattering_size_mu_s * o.scattering_size_nu;
    require(texels <= (1LL << 26), "scattering table size", std::to_string(texels) + " texels",
            "<= 67108864 texels (1 GiB of float RGBA per component)");
  }
}

std::vector<std::string> quadrature_warnings(const atmosphere::Atmosphere& a, const BakeOptions& o) {
  std::vector<std::string> out;
  auto check = [&](int samples, const char* option) {
    // Shortest segment of a vertical ray from the ground (bake.cl: q^S = 64).
    const int segments = samples / kNodesPerSegment;
    const double q = std::exp2(6.0 / segments);
    const double first_m = a.thickness_m() * (q - 1.0) / 63.0;
    double beta = 0.0;
    for (int c = 0; c < 3; ++c)
      beta = std::max(beta, (a.rayleigh.present ? a.rayleigh.extinction_per_m[c] : 0.0) +
                                (a.mie.present ? a.mie.extinction_per_m[c] : 0.0));
    const double tau = beta * first_m;
    if (tau > 0.5) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "optically thick atmosphere: the first quadrature segment of a vertical ray "
                    "(%.0f m at %s %d) has optical depth %.3g > 0.5, so the tables will be "
                    "inaccurate; check them with `skylut accuracy` (a larger %s shortens the "
                    "segment, up to 192)",
                    first_m, option, samples, tau, option);
      out.push_back(msg);
    }
  };
  if (o.scattering) check(o.scattering_samples, "--samples");
  if (o.transmittance || o.scattering) check(o.transmittance_samples, "--transmittance-samples");

  // Shapes the table mapping resolves poorly (Bruneton 2017's r and mu axes follow an Earth-like
  // thin shell of decaying air). Measured with `skylut accuracy --count 300` at the default
  // sizes, radiance p99 with the sun up: the Earth 0.79 %; thickness / radius 1: 1.4 %, 10:
  // 10 %, 100: 13 %, 1e5 (a 1 m planet): 144 % (transmittance p99 24 %); density at the top /
  // at the ground exp(-1): 3.1 %, 1 (constant): 12.6 %. The limits lie between the measured
  // good and bad cases: thickness / radius > 3, top density > 0.6 of the ground's.
  if (a.thickness_m() > 3.0 * a.bottom_radius_m) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "atmosphere thicker than 3 planet radii (%.3g m of air on a %.3g m planet, ratio "
                  "%.3g): the tables resolve such a shell poorly (measured radiance p99 10 %% at "
                  "ratio 10, 144 %% at 1e5); check them with `skylut accuracy`",
                  a.thickness_m(), a.bottom_radius_m, a.thickness_m() / a.bottom_radius_m);
    out.push_back(msg);
  }
  for (const atmosphere::ScatteringComponent* c : {&a.rayleigh, &a.mie}) {
    if (!c->present) continue;
    // rho(top) = exp(-thickness / H), 1 for a constant density.
    const double top_density = std::exp(-a.thickness_m() * c->density.inverse_scale_height_per_m());
    if (top_density > 0.6) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "%s density at the top of the atmosphere is %.3g of the ground's (> 0.6): the "
                    "tables resolve nearly uniform air poorly (measured radiance p99 12.6 %% for a "
                    "constant density); check them with `skylut accuracy`",
                    c == &a.rayleigh ? "rayleigh" : "mie", top_density);
      out.push_back(msg);
    }
  }

  // Float32 precision of radii: the kernels and the runtime hold r in float32, rounded by up to
  // half the spacing at the top radius, 2^(floor(log2 r) - 24) (24-bit significand). An altitude
  // error dh changes an exponential density by exp(dh / H) - 1, about dh / H: beyond 1 % of the
  // smallest scale height (or of the thickness, for constant densities) the tables cannot
  // resolve the air near the ground (a 1e12 m planet: dh = 32768 m against H = 1200 m).
  {
    const float top = static_cast<float>(a.top_radius_m);
    const double rounding_m =
        0.5 * static_cast<double>(std::nextafter(top, std::numeric_limits<float>::infinity()) - top);
    double length_m = a.thickness_m();
    const char* length_name = "the atmosphere's thickness";
    for (const atmosphere::ScatteringComponent* c : {&a.rayleigh, &a.mie})
      if (c->present && c->density.type == atmosphere::DensityType::exponential &&
          c->density.scale_height_m < length_m) {
        length_m = c->density.scale_height_m;
        length_name = c == &a.rayleigh ? "rayleigh.density.scale_height_m" : "mie.density.scale_height_m";
      }
    if (rounding_m > 0.01 * length_m) {
      char msg[400];
      std::snprintf(msg, sizeof msg,
                    "float32 precision: radii near top_radius_m = %.6g m round by up to %.6g m, %.3g "
                    "times %s (%.6g m; the limit is 0.01), so the tables cannot resolve altitudes "
                    "near the ground and will be inaccurate; a smaller planet radius keeps them "
                    "resolved",
                    a.top_radius_m, rounding_m, rounding_m / length_m, length_name, length_m);
      out.push_back(msg);
    }
  }
  return out;
}

std::vector<std::string> list_opencl_devices() {
  std::vector<std::string> out;
  const auto devices = all_devices();
  for (std::size_t i = 0; i < devices.size(); ++i) out.push_back(std::to_string(i) + ": " + devices[i].label);
  return out;
}

struct OpenClGenerator::Impl {
  DeviceEntry entry;
  cl::Context context;
  cl::CommandQueue queue;
  cl::Program program;
  double build_s = 0.0;
};

OpenClGenerator::OpenClGenerator(const std::string& selector) : impl_(std::make_unique<Impl>()) {
  const auto devices = all_devices();
  if (devices.empty()) {
    throw GeneratorError(
        "no OpenCL platform or device found; install an OpenCL driver (on Debian: "
        "apt-get install pocl-opencl-icd for the CPU) and check with `clinfo -l`");
  }
  const DeviceEntry* chosen = nullptr;
  if (selector.empty()) {
    for (const auto& d : devices)
      if (d.device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU) { chosen = &d; break; }
    if (!chosen) chosen = &devices.front();
  } else if (std::all_of(selector.begin(), selector.end(), ::isdigit)) {
    const std::size_t i = std::stoul(selector);
    if (i < devices.size()) chosen = &devices[i];
  } else {
    for (const auto& d : devices)
      if (lower(d.label).find(lower(selector)) != std::string::npos) { chosen = &d; break; }
  }
  if (!chosen) {
    std::string list;
    for (const auto& s : list_opencl_devices()) list += "\n  " + s;
    throw GeneratorError("--device '" + selector + "' matches no OpenCL device; found:" + list);
  }
  impl_->entry = *chosen;
  try {
    impl_->context = cl::Context(impl_->entry.device);
    impl_->queue = cl::CommandQueue(impl_->context, impl_->entry.device, CL_QUEUE_PROFILING_ENABLE);
    const auto t0 = std::chrono::steady_clock::now();
    impl_->program = cl::Program(impl_->context, detail::generator_program_source());
    try {
      // OpenCL C 1.2 and nothing else: no -cl-fast-relaxed-math, no -cl-mad-enable.
      impl_->program.build({impl_->entry.device}, "-cl-std=CL1.2");
    } catch (const cl::BuildError& e) {
      std::string log;
      for (const auto& [dev, text] : e.getBuildLog()) log += text;
      throw GeneratorError("OpenCL kernels failed to build on " + impl_->entry.label +
                           ":\n" + log);
    }
    impl_->build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } catch (const cl::Error& e) {
    throw GeneratorError("OpenCL setup on " + impl_->entry.label + ": " + cl_error(e));
  }
}

OpenClGenerator::~OpenClGenerator() = default;

const std::string& OpenClGenerator::device_name() const { return impl_->entry.label; }
double OpenClGenerator::build_seconds() const { return impl_->build_s; }

BakedTables OpenClGenerator::bake(const atmosphere::Atmosphere& atmosphere, const BakeOptions& o,
                                  const BakeProgress& progress) const {
  atmosphere::validate_atmosphere(atmosphere, atmosphere.name.empty() ? "atmosphere" : atmosphere.name);
  validate_bake_options(o);
  const auto wall0 = std::chrono::steady_clock::now();
  BakedTables out;
  out.timing.device = impl_->entry.label;
  out.timing.build_s = impl_->build_s;
  out.timing.warnings = quadrature_warnings(atmosphere, o);

  const std::string atmosphere_json = atmosphere::atmosphere_to_json(atmosphere);
  // Mapping version 2: the sun axis of every altitude runs from its own horizon to the zenith,
  // so the lowest sun stored is the top's horizon (every sun below it leaves the whole
  // atmosphere in the planet's shadow as seen from the camera's zenith); o.max_sun_zenith_deg
  // no longer shapes the table.
  // With a scene profile (docs/profiles.md) the lowest sun is also bounded by the domain: the
  // horizon of its highest altitude, and its largest sun zenith.
  const double h_min = o.altitude_min_m, h_max = o.altitude_max_m < 0.0 ? atmosphere.thickness_m() : o.altitude_max_m;
  const double mu_s_lo = lut_formats::sun_cosine(o.sun_zenith_max_deg), mu_s_hi = lut_formats::sun_cosine(o.sun_zenith_min_deg);
  if (o.scattering && (h_min < 0.0 || h_max > atmosphere.thickness_m() || h_min > h_max))
    throw std::invalid_argument("scattering altitude domain [" + std::to_string(h_min) + ", " + std::to_string(h_max) +
                                "] m: outside the atmosphere [0, " + std::to_string(atmosphere.thickness_m()) + "] m");
  const double mu_s_min = std::max(shared_math::f64::skylut_horizon_mu(atmosphere.bottom_radius_m, h_max), mu_s_lo);
  const auto gl = detail::gauss_legendre(kNodesPerSegment);
  std::vector<cl_float> gl_data;
  for (double v : gl.nodes) gl_data.push_back(static_cast<cl_float>(v));
  for (double v : gl.weights) gl_data.push_back(static_cast<cl_float>(v));
  for (double v : gl.cumulative) gl_data.push_back(static_cast<cl_float>(v));

  const atmosphere::Rgb zero{0, 0, 0};
  const atmosphere::Rgb& ext_r = atmosphere.rayleigh.present ? atmosphere.rayleigh.extinction_per_m : zero;
  const atmosphere::Rgb& ext_m = atmosphere.mie.present ? atmosphere.mie.extinction_per_m : zero;
  const Shell shell{float4(ext_r), float4(ext_m), static_cast<cl_float>(atmosphere.bottom_radius_m),
                    static_cast<cl_float>(atmosphere.thickness_m()),
                    static_cast<cl_float>(atmosphere.rayleigh.density.inverse_scale_height_per_m()),
                    static_cast<cl_float>(atmosphere.mie.density.inverse_scale_height_per_m()),
                    float4(atmosphere.absorption.present ? atmosphere.absorption.extinction_per_m : zero),
                    static_cast<cl_float>(atmosphere.absorption.density.inverse_scale_height_per_m()),
                    static_cast<cl_float>(atmosphere.absorption.density.tent_center_altitude_m()),
                    static_cast<cl_float>(atmosphere.absorption.density.tent_inverse_half_width_per_m()),
                    atmosphere.absorption.present ? 1 : 0};
  const atmosphere::Rgb sca_r = scattering_or_zero(atmosphere.rayleigh);
  const atmosphere::Rgb sca_m = scattering_or_zero(atmosphere.mie);

  auto metadata = [&](lut_formats::TableKind kind) {
    lut_formats::TableMetadata m;
    m.kind = kind;
    m.bottom_radius_m = atmosphere.bottom_radius_m;
    m.top_radius_m = atmosphere.top_radius_m;
    m.atmosphere_json = atmosphere_json;
    m.generator_version = kVersion;
    m.quadrature = kQuadratureRule;
    m.profile_json = o.profile_json;
    return m;
  };

  try {
    cl::Context& ctx = impl_->context;
    cl::CommandQueue& q = impl_->queue;
    cl::Buffer gl_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, gl_data.size() * sizeof(cl_float),
                      gl_data.data());

    // 1. Optical depth to the top on the transmittance grid (also what the scattering kernel
    //    looks the sun's transmittance up in).
    const int tw = o.transmittance_size_mu, th = o.transmittance_size_r;
    const std::size_t t_count = static_cast<std::size_t>(tw) * th;
    std::vector<ViewRay> t_geometry = view_rays(lut_formats::view_texels(atmosphere, th, tw));
    cl::Buffer t_geom_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, t_count * sizeof(ViewRay),
                          t_geometry.data());
    cl::Buffer tau_buf(ctx, CL_MEM_READ_WRITE, t_count * sizeof(cl_float4));
    cl::Kernel tk(impl_->program, "skylut_optical_depth");
    tk.setArg(0, t_geom_buf);
    tk.setArg(1, shell);
    tk.setArg(2, gl_buf);
    tk.setArg(3, static_cast<cl_int>(o.transmittance_samples / kNodesPerSegment));
    tk.setArg(4, tau_buf);
    cl::Event t_event;
    q.enqueueNDRangeKernel(tk, cl::NullRange, cl::NDRange(t_count),
                           local_range_1d(tk, impl_->entry.device, t_count), nullptr, &t_event);
    std::vector<cl_float4> tau(t_count);
    q.enqueueReadBuffer(tau_buf, CL_TRUE, 0, t_count * sizeof(cl_float4), tau.data());
    out.timing.transmittance_kernel_s = event_seconds(t_event);
    if (progress) progress("transmittance", 1.0);

    if (o.transmittance) {
      lut_formats::Table table;
      table.meta = metadata(lut_formats::TableKind::transmittance);
      table.meta.size_mu = tw;
      table.meta.size_r = th;
      table.meta.samples = o.transmittance_samples;
      table.pixels.reserve(t_count * 3);
      for (const auto& v : tau)
        for (int c = 0; c < 3; ++c) table.pixels.push_back(v.s[c]);  // optical depth
      out.transmittance = std::move(table);
    }

    // 2. Single scattering, one altitude slice per launch.
    if (o.scattering) {
      const int nr = o.scattering_size_r, nmu = o.scattering_size_mu;
      const int nmus = o.scattering_size_mu_s, nnu = o.scattering_size_nu;
      const int width = nnu * nmus, height = nr * nmu;
      const std::size_t count = static_cast<std::size_t>(width) * height;
      std::vector<ViewRay> rows = view_rays(lut_formats::view_texels(atmosphere, nr, nmu, h_min, h_max));
      std::vector<cl_float> mu_s;
      for (double v : lut_formats::scattering_mu_s(atmosphere, nr, nmus, h_min, h_max, mu_s_lo, mu_s_hi)) mu_s.push_back(static_cast<cl_float>(v));
      cl::Buffer rows_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rows.size() * sizeof(ViewRay), rows.data());
      cl::Buffer mus_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, mu_s.size() * sizeof(cl_float), mu_s.data());
      // The multiple component's own sun axis (docs/lut_format.md "Multiple scattering"):
      // uniform in mu_s, reaching below every altitude's horizon.
      lut_formats::TableMetadata sun_axis;
      sun_axis.sun_zenith_min_deg = o.sun_zenith_min_deg;
      sun_axis.sun_zenith_max_deg = o.sun_zenith_max_deg;
      std::vector<cl_float> multiple_mu_s;
      for (double v : lut_formats::multiple_scattering_mu_s(nr, nmus, sun_axis.multiple_mu_s_range()))
        multiple_mu_s.push_back(static_cast<cl_float>(v));
      cl::Buffer ms_mus_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, multiple_mu_s.size() * sizeof(cl_float),
                            multiple_mu_s.data());
      // A component left out gets a one-texel placeholder (the kernel never writes it).
      cl::Buffer ray_buf(ctx, CL_MEM_WRITE_ONLY, (o.rayleigh ? count : 1) * sizeof(cl_float4));
      cl::Buffer mie_buf(ctx, CL_MEM_WRITE_ONLY, (o.mie ? count : 1) * sizeof(cl_float4));
      // Shared quadrature nodes per view ray (row). A ray cut at its perigee gets
      // max(m, round(S f)) segments per piece (m = (S + 1) / 2, f the piece's share of the
      // ray; skylut_segments_for in bake.cl), so at most m + S in all.
      const int segments = o.scattering_samples / kNodesPerSegment;
      const int max_nodes = (segments + (segments + 1) / 2) * kNodesPerSegment;
      const std::size_t row_count = rows.size();
      cl::Buffer nodes(ctx, CL_MEM_READ_WRITE, row_count * max_nodes * sizeof(RayNode));
      cl::Buffer node_count(ctx, CL_MEM_READ_WRITE, row_count * sizeof(cl_int));
      auto ray_nodes = [&](const cl::Buffer& rays, cl::Buffer& nodes_out, cl::Buffer& count_out) {
        cl::Kernel rk(impl_->program, "skylut_view_ray_nodes");
        rk.setArg(0, rays);
        rk.setArg(1, shell);
        rk.setArg(2, gl_buf);
        rk.setArg(3, static_cast<cl_int>(segments));
        rk.setArg(4, static_cast<cl_int>(max_nodes));
        rk.setArg(5, nodes_out);
        rk.setArg(6, count_out);
        cl::Event r_event;
        q.enqueueNDRangeKernel(rk, cl::NullRange, cl::NDRange(row_count),
                               local_range_1d(rk, impl_->entry.device, row_count), nullptr, &r_event);
        r_event.wait();
        return event_seconds(r_event);
      };
      out.timing.scattering_kernel_s += ray_nodes(rows_buf, nodes, node_count);

      // Multiple scattering (Hillaire 2020): the table Psi_ms over altitude x sun zenith cosine,
      // from the transmittance table just computed; the scattering kernel integrates it along
      // every texel's ray into the multiple component.
      // Or iterated orders (Bruneton 2017, multiple_orders.cpp): the summed scattering density on
      // the orders' own grid, which the scattering kernel integrates along each texel's ray.
      const bool with_approx = o.multiple_scattering == MultipleScattering::approx;
      const bool with_orders = o.multiple_scattering == MultipleScattering::orders;
      const bool with_ms = with_approx || with_orders;
      const int ms_h = with_approx ? o.multiple_scattering_size_h : 0, ms_mu_s = o.multiple_scattering_size_mu_s;
      // The multiple component's texel rows: its own view axis (mapping version 4, uniform in
      // angle near the zenith and the nadir; docs/lut_format.md "Multiple scattering"), with
      // their own quadrature nodes.
      cl::Buffer ms_rows_buf = rows_buf, ms_nodes = nodes, ms_node_count = node_count;
      if (with_ms) {
        std::vector<ViewRay> ms_rows = view_rays(
            lut_formats::view_texels(atmosphere, nr, nmu, h_min, h_max, lut_formats::ViewAxis::multiple));
        ms_rows_buf = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, ms_rows.size() * sizeof(ViewRay),
                                 ms_rows.data());
        ms_nodes = cl::Buffer(ctx, CL_MEM_READ_WRITE, row_count * max_nodes * sizeof(RayNode));
        ms_node_count = cl::Buffer(ctx, CL_MEM_READ_WRITE, row_count * sizeof(cl_int));
        out.timing.multiple_scattering_kernel_s += ray_nodes(ms_rows_buf, ms_nodes, ms_node_count);
      }
      cl::Buffer orders_density(ctx, CL_MEM_READ_ONLY, sizeof(cl_float4)), orders_density_log = orders_density;
      cl::Buffer orders_nodes = orders_density;  // the table rows' nodes on the density's grid
      OrdersGrid orders_grid;
      if (with_orders) {
        OrdersInputs in{ctx, q, impl_->program, impl_->entry.device, shell, gl_buf, tau_buf, tw, th, segments,
                        o.multiple_scattering_max_orders, o.multiple_scattering_tolerance, nullptr};
        // Per order; the orders stop early once converged, and then report 100 %.
        if (progress) in.progress = [&progress](double f) { progress("multiple scattering", f); };
        OrdersResult r = iterate_orders(atmosphere, in, orders_grid);
        orders_density = r.density_sum;
        orders_density_log = r.density_sum_log;
        out.timing.multiple_scattering_kernel_s += r.kernel_s;
        orders_nodes = orders_view_nodes(in, orders_grid, atmosphere, ms_rows_buf, row_count, ms_nodes, ms_node_count,
                                         max_nodes, out.timing.multiple_scattering_kernel_s);
        out.timing.multiple_scattering_orders = r.orders;
        out.timing.multiple_scattering_order_share = r.order_share;
        out.timing.multiple_scattering_tail_change = r.tail_change;
        if (!r.converged) {
          char msg[400];
          std::snprintf(msg, sizeof msg,
                        "multiple scattering by orders did not converge: order %d, the last computed, still added "
                        "%.3g %% of the radiance somewhere and changed the estimate with the orders above it by "
                        "%.3g %% (the orders stop below %.3g %%), so the tables may lack part of the orders above "
                        "it; a larger --max-orders (up to 64) computes more",
                        r.orders, 100.0 * r.order_share.back(),
                        r.tail_change.empty() ? 100.0 : 100.0 * r.tail_change.back(), 100.0 * in.tolerance);
          out.timing.warnings.push_back(msg);
        }
        if (progress) progress("multiple scattering", 1.0);
      }
      cl::Buffer psi_buf(ctx, CL_MEM_READ_WRITE, std::size_t(std::max(1, ms_h * ms_mu_s)) * sizeof(cl_float4));
      cl::Buffer ms_out_buf(ctx, CL_MEM_WRITE_ONLY, (with_ms ? count : 1) * sizeof(cl_float4));
      const atmosphere::Rgb albedo = atmosphere.ground_albedo;
      if (with_approx) {
        cl::Kernel mk(impl_->program, "skylut_multiple_scattering_approx");
        mk.setArg(0, shell);
        mk.setArg(1, float4(sca_r));
        mk.setArg(2, float4(sca_m));
        mk.setArg(3, float4(albedo));
        mk.setArg(4, tau_buf);
        mk.setArg(5, static_cast<cl_int>(tw));
        mk.setArg(6, static_cast<cl_int>(th));
        mk.setArg(7, gl_buf);
        mk.setArg(8, static_cast<cl_int>(ms_h));
        mk.setArg(9, static_cast<cl_int>(ms_mu_s));
        mk.setArg(10, static_cast<cl_int>(kMultipleScatteringSegments));
        mk.setArg(11, static_cast<cl_int>(kMultipleScatteringMuSegments));
        mk.setArg(12, static_cast<cl_int>(kMultipleScatteringAzimuths));
        mk.setArg(13, psi_buf);
        cl::Event m_event;
        q.enqueueNDRangeKernel(mk, cl::NullRange, cl::NDRange(ms_h, ms_mu_s), cl::NullRange, nullptr, &m_event);
        m_event.wait();
        out.timing.multiple_scattering_kernel_s += event_seconds(m_event);
        if (progress) progress("multiple scattering", 1.0);
      }

      cl::Kernel sk(impl_->program, "skylut_single_scattering");
      ScatteringLaunch launch{nmu, nmus, nnu, 0, tw, th, segments, max_nodes, (o.rayleigh ? 1 : 0) | (o.mie ? 2 : 0)};
      constexpr int kLaunchArg = 2;
      sk.setArg(0, rows_buf);
      sk.setArg(1, mus_buf);
      sk.setArg(kLaunchArg, launch);
      sk.setArg(3, shell);
      sk.setArg(4, tau_buf);
      sk.setArg(5, gl_buf);
      sk.setArg(6, nodes);
      sk.setArg(7, node_count);
      sk.setArg(8, ray_buf);
      sk.setArg(9, mie_buf);
      sk.setArg(10, psi_buf);
      sk.setArg(11, static_cast<cl_int>(ms_h));
      sk.setArg(12, static_cast<cl_int>(ms_mu_s));
      sk.setArg(13, float4(sca_r));
      sk.setArg(14, float4(sca_m));
      sk.setArg(15, ms_out_buf);
      sk.setArg(16, orders_density);
      sk.setArg(17, orders_density_log);
      constexpr int kOrdersSizeArg = 18;
      sk.setArg(kOrdersSizeArg, static_cast<cl_int>(with_orders ? orders_grid.size_r : 0));
      sk.setArg(19, static_cast<cl_int>(orders_grid.size_mu));
      sk.setArg(20, static_cast<cl_int>(orders_grid.size_mu_s));
      sk.setArg(21, static_cast<cl_int>(orders_grid.size_nu));
      sk.setArg(22, static_cast<cl_float>(orders_grid.mu_s_lo));
      sk.setArg(23, static_cast<cl_float>(orders_grid.altitude_min_m));
      sk.setArg(24, orders_nodes);
      const cl::NDRange local(local_range_1d(sk, impl_->entry.device, std::size_t(width))[0], 1);
      // Per altitude slice: single scattering at the table's sun axis, then (with multiple
      // scattering) the multiple component alone at its own sun axis (no single-scattering
      // components, the multiple-scattering source on).
      const int components = launch.components;
      for (int i_r = 0; i_r < nr; ++i_r) {
        launch.r_first = i_r;
        for (const bool multiple : {false, true}) {
          if (multiple && !with_ms) continue;
          launch.components = multiple ? 0 : components;
          sk.setArg(0, multiple ? ms_rows_buf : rows_buf);
          sk.setArg(1, multiple ? ms_mus_buf : mus_buf);
          sk.setArg(6, multiple ? ms_nodes : nodes);
          sk.setArg(7, multiple ? ms_node_count : node_count);
          sk.setArg(kLaunchArg, launch);
          sk.setArg(11, static_cast<cl_int>(multiple ? ms_h : 0));
          sk.setArg(kOrdersSizeArg, static_cast<cl_int>(multiple && with_orders ? orders_grid.size_r : 0));
          cl::Event e;
          q.enqueueNDRangeKernel(sk, cl::NullRange, cl::NDRange(width, nmu), local, nullptr, &e);
          e.wait();
          (multiple ? out.timing.multiple_scattering_kernel_s : out.timing.scattering_kernel_s) += event_seconds(e);
        }
        if (progress) progress("scattering", double(i_r + 1) / nr);
      }
      std::vector<cl_float4> ray(count), mie(count), ms_source(with_ms ? count : 0);
      if (o.rayleigh) q.enqueueReadBuffer(ray_buf, CL_TRUE, 0, count * sizeof(cl_float4), ray.data());
      if (with_ms) q.enqueueReadBuffer(ms_out_buf, CL_TRUE, 0, count * sizeof(cl_float4), ms_source.data());
      if (o.mie) q.enqueueReadBuffer(mie_buf, CL_TRUE, 0, count * sizeof(cl_float4), mie.data());

      lut_formats::Table table;
      table.meta = metadata(lut_formats::TableKind::scattering);
      table.meta.size_r = nr;
      table.meta.size_mu = nmu;
      table.meta.size_mu_s = nmus;
      table.meta.size_nu = nnu;
      table.meta.mu_s_min = mu_s_min;
      table.meta.samples = o.scattering_samples;
      table.meta.precision = o.scattering_precision;
      table.meta.altitude_min_m = h_min;
      table.meta.altitude_max_m = h_max;
      table.meta.sun_zenith_min_deg = o.sun_zenith_min_deg;
      table.meta.sun_zenith_max_deg = o.sun_zenith_max_deg;
      table.meta.rayleigh = o.rayleigh;
      table.meta.mie = o.mie;
      table.meta.multiple = with_ms;
      table.meta.multiple_scattering = to_string(o.multiple_scattering);
      table.pixels.reserve(count * table.meta.channel_names().size());
      // Log-encoded: filtering ln S interpolates geometrically, exact for the exponential
      // fall-off with altitude and far better at the shadow's edge (docs/accuracy.md).
      auto encode = [](double v) { return static_cast<float>(std::log(std::max(v, lut_formats::kScatteringFloor))); };
      for (std::size_t i = 0; i < count; ++i) {
        if (o.rayleigh)
          for (int c = 0; c < 3; ++c) table.pixels.push_back(encode(sca_r[c] * ray[i].s[c]));
        if (o.mie)
          for (int c = 0; c < 3; ++c) table.pixels.push_back(encode(sca_m[c] * mie[i].s[c]));
        if (with_ms)
          for (int c = 0; c < 3; ++c) table.pixels.push_back(encode(ms_source[i].s[c]));
      }
      out.scattering = std::move(table);
    }
  } catch (const cl::Error& e) {
    throw GeneratorError("OpenCL bake on " + impl_->entry.label + ": " + cl_error(e));
  }
  out.timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace skylut::generator
