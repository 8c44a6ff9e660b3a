// GpuSky: the embedded flattened GLSL runtime + sky_queries.comp, compiled per method with
// glslang, run through skylut::vulkan::ComputeContext.
#include "skylut/render/gpu_sky.hpp"
#include "skylut_math/shared_math.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include "render_shaders.hpp"
#include "skylut/render/raymarch_limits.hpp"

namespace skylut::render {
namespace {

std::string embedded(const std::string& key) {
  for (const auto& [name, text] : detail::embedded_render_shaders())
    if (name == key) return std::string(text);
  throw std::logic_error("render shader not embedded: " + key);
}

// A 2D or 3D texture for the shader's sampler at `binding`; an absent table becomes a 2^n
// texture of zeros so the descriptor layout stays the same (the ray-march never reads it).
vulkan::Texture texture(std::uint32_t binding, const std::optional<runtime_cpp::EngineTexture>& t, bool is_3d) {
  vulkan::Texture out;
  out.binding = binding;
  out.is_3d = is_3d;
  if (t) {
    out.width = static_cast<std::uint32_t>(t->width);
    out.height = static_cast<std::uint32_t>(t->height);
    out.depth = static_cast<std::uint32_t>(t->depth);
    out.rgba = t->rgba;
  } else {
    out.width = out.height = 2;
    out.depth = is_3d ? 2 : 1;
    out.rgba.assign(static_cast<std::size_t>(out.width) * out.height * out.depth * 4, 0.0f);
  }
  return out;
}

template <class T>
std::vector<std::byte> bytes_of(const T* data, std::size_t count) {
  std::vector<std::byte> out(sizeof(T) * count);
  std::memcpy(out.data(), data, out.size());
  return out;
}

}  // namespace

const char* to_string(Method method) {
  switch (method) {
    case Method::lut: return "lut";
    case Method::lut_manual: return "lut-manual";
    case Method::raymarch: return "raymarch";
    case Method::skyview: return "skyview";
    case Method::aerial: return "aerial";
    case Method::irradiance: return "irradiance";
  }
  return "?";
}

GpuSky::GpuSky(vulkan::ComputeContext& context, runtime_cpp::EngineTables tables)
    : context_(context), tables_(std::move(tables)) {
  textures_.push_back(texture(1, tables_.transmittance, false));
  textures_.push_back(texture(2, tables_.scattering_rayleigh, true));
  textures_.push_back(texture(3, tables_.scattering_mie, true));
}

const std::vector<std::uint32_t>& GpuSky::program(Method method, bool compensated_ground) {
  auto it = programs_.find({method, compensated_ground});
  if (it != programs_.end()) return it->second;
  std::vector<std::string> defines;
  if (method == Method::lut_manual) defines.push_back("SKYLUT_MANUAL_FILTERING");
  if (method == Method::raymarch) defines.push_back("SKYLUT_QUERY_RAYMARCH");
  if (method == Method::skyview) defines.push_back("SKYLUT_QUERY_SKYVIEW");
  if (method == Method::aerial) defines.push_back("SKYLUT_QUERY_AERIAL");
  if (method == Method::irradiance) defines.push_back("SKYLUT_QUERY_IRRADIANCE");
  if (compensated_ground) defines.push_back("SKYLUT_COMPENSATED_GROUND");
  // The switches the tables allow (a scene profile's: fixed axes, a component left out).
  if (method != Method::raymarch)
    defines.insert(defines.end(), tables_.glsl_defines.begin(), tables_.glsl_defines.end());
  // The runtime's flattened 450 file after #version, then the query shader.
  const std::string source = "#version 450\n" + embedded("skylut_glsl450.glsl") + "\n" +
                             embedded("sky_queries.comp");
  return programs_[{method, compensated_ground}] = vulkan::compile_compute_shader(
             source, std::string("sky_queries.comp (") + to_string(method) + ")", {}, defines);
}

const std::vector<std::uint32_t>& GpuSky::skyview_build_program() {
  if (skyview_build_program_.empty()) {
    const std::string source = "#version 450\n" + embedded("skylut_glsl450.glsl") + "\n" +
                               embedded("skyview_build.comp");
    skyview_build_program_ =
        vulkan::compile_compute_shader(source, "skyview_build.comp", {}, tables_.glsl_defines);
  }
  return skyview_build_program_;
}

void GpuSky::build_skyview(const runtime_cpp::SkylutSkyViewBlock& block, int repetitions, QueryRun& run) {
  const int columns = static_cast<int>(block.size_nu), rows = static_cast<int>(block.size_mu);
  // Rayleigh, Mie and, with the table's multiple component, multiple scattering (SkyViewSize).
  const int width = (tables_.params.scattering_has_multiple > 0.5f ? 3 : 2) * columns;
  std::vector<vulkan::Buffer> buffers(3);
  buffers[0] = {0, vulkan::BufferKind::uniform, bytes_of(&tables_.params, 1), false};
  buffers[1] = {8, vulkan::BufferKind::uniform, bytes_of(&block, 1), false};
  buffers[2] = {6, vulkan::BufferKind::storage,
                std::vector<std::byte>(static_cast<std::size_t>(width) * rows * 16), true};
  run.build_timing = context_.run(skyview_build_program(), textures_, buffers,
                                  static_cast<std::uint32_t>((columns + 7) / 8),
                                  static_cast<std::uint32_t>((rows + 7) / 8), 1, std::max(repetitions, 1));
  run.skyview_built = true;
  vulkan::Texture t;
  t.binding = 7;
  t.width = static_cast<std::uint32_t>(width);
  t.height = static_cast<std::uint32_t>(rows);
  t.rgba.resize(static_cast<std::size_t>(width) * rows * 4);
  std::memcpy(t.rgba.data(), buffers[2].data.data(), buffers[2].data.size());
  skyview_texture_ = std::move(t);
  skyview_block_ = block;
}

void GpuSky::set_aerial_shape(const runtime_cpp::AerialVolumeShape& shape) {
  runtime_cpp::validate(shape, runtime_cpp::aerial_blocks(tables_.params.scattering_has_multiple > 0.5f));
  aerial_shape_ = shape;
}

const std::vector<std::uint32_t>& GpuSky::aerial_build_program() {
  if (aerial_build_program_.empty()) {
    const std::string source = "#version 450\n" + embedded("skylut_glsl450.glsl") + "\n" +
                               embedded("aerial_build.comp");
    aerial_build_program_ = vulkan::compile_compute_shader(source, "aerial_build.comp", {}, tables_.glsl_defines);
  }
  return aerial_build_program_;
}

void GpuSky::build_aerial(const runtime_cpp::SkylutAerialBlock& block, int repetitions, QueryRun& run) {
  const int columns = static_cast<int>(block.size_nu), rows = static_cast<int>(block.size_mu),
            slices = static_cast<int>(block.slices);
  const int blocks = runtime_cpp::aerial_blocks(tables_.params.scattering_has_multiple > 0.5f);
  const std::size_t texels = static_cast<std::size_t>(blocks * columns) * rows * slices;
  std::vector<vulkan::Buffer> buffers(3);
  buffers[0] = {0, vulkan::BufferKind::uniform, bytes_of(&tables_.params, 1), false};
  buffers[1] = {10, vulkan::BufferKind::uniform, bytes_of(&block, 1), false};
  buffers[2] = {6, vulkan::BufferKind::storage, std::vector<std::byte>(texels * 16), true};
  run.aerial_build_timing = context_.run(aerial_build_program(), textures_, buffers,
                                         static_cast<std::uint32_t>((columns + 7) / 8),
                                         static_cast<std::uint32_t>((rows + 7) / 8), 1, std::max(repetitions, 1));
  run.aerial_built = true;
  vulkan::Texture t;
  t.binding = 9;
  t.is_3d = true;
  t.width = static_cast<std::uint32_t>(blocks * columns);
  t.height = static_cast<std::uint32_t>(rows);
  t.depth = static_cast<std::uint32_t>(slices);
  t.rgba.resize(texels * 4);
  std::memcpy(t.rgba.data(), buffers[2].data.data(), buffers[2].data.size());
  aerial_texture_ = std::move(t);
  aerial_block_ = block;
}

int irradiance_slots() {
  return 4 * SKYLUT_IRRADIANCE_ZENITH_NODES * SKYLUT_IRRADIANCE_AZIMUTH_NODES;
}

QueryRun GpuSky::evaluate(const std::vector<SkyQuery>& queries, const QueryOptions& options) {
  if (queries.empty()) return {};
  const bool needs_tables = options.method != Method::raymarch;
  if (needs_tables && (!tables_.transmittance || (!tables_.scattering_rayleigh && !tables_.scattering_mie)))
    throw std::invalid_argument("GpuSky: method '" + std::string(to_string(options.method)) +
                                "' needs the transmittance and scattering tables");
  if (options.view_steps < 1 || options.light_steps < 1)
    throw std::invalid_argument("GpuSky: ray-march steps must be >= 1");
  // Beyond this bound lavapipe/llvmpipe cut the loops short and return a ray too dark.
  if (options.method == Method::raymarch)
    if (const std::string why = raymarch_steps_problem(options.view_steps, options.light_steps); !why.empty())
      throw std::invalid_argument("GpuSky: " + why);
  QueryRun run;
  std::vector<vulkan::Buffer> frame_buffers;
  if (options.method == Method::skyview) {
    // One camera and one sun: the texture is theirs.
    const SkyQuery& first = queries.front();
    for (const SkyQuery& q : queries) {
      if (q.altitude_m != first.altitude_m || q.mu_s != first.mu_s)
        throw std::invalid_argument("GpuSky: method 'skyview' needs one camera altitude and one sun for all "
                                    "queries (got altitudes " + std::to_string(first.altitude_m) + " and " +
                                    std::to_string(q.altitude_m) + " m, sun cosines " +
                                    std::to_string(first.mu_s) + " and " + std::to_string(q.mu_s) + ")");
      if (q.distance_m < kWholeRay)
        throw std::invalid_argument("GpuSky: method 'skyview' evaluates whole view rays only (got distance " +
                                    std::to_string(q.distance_m) + " m)");
    }
    run.skyview_size = runtime_cpp::skyview_size(tables_.params, options.skyview_refinement);
    const runtime_cpp::SkylutSkyViewBlock block =
        runtime_cpp::make_skyview_block(run.skyview_size, first.altitude_m, first.mu_s);
    if (options.rebuild_skyview || !skyview_texture_ || std::memcmp(&block, &skyview_block_, sizeof block) != 0)
      build_skyview(block, options.repetitions, run);
    frame_buffers.push_back({8, vulkan::BufferKind::uniform, bytes_of(&skyview_block_, 1), false});
  }
  if (options.method == Method::aerial) {
    // One camera inside the atmosphere and one sun: the volume is theirs.
    const SkyQuery& first = queries.front();
    for (const SkyQuery& q : queries) {
      if (q.altitude_m != first.altitude_m || q.mu_s != first.mu_s)
        throw std::invalid_argument("GpuSky: method 'aerial' needs one camera altitude and one sun for all "
                                    "queries (got altitudes " + std::to_string(first.altitude_m) + " and " +
                                    std::to_string(q.altitude_m) + " m, sun cosines " +
                                    std::to_string(first.mu_s) + " and " + std::to_string(q.mu_s) + ")");
      if (!(q.distance_m < kWholeRay))
        throw std::invalid_argument("GpuSky: method 'aerial' evaluates points at a distance only (got the "
                                    "whole view ray)");
    }
    if (!(first.altitude_m >= 0.0f && first.altitude_m <= tables_.params.thickness_m))
      throw std::invalid_argument("GpuSky: method 'aerial' needs a camera inside the atmosphere (altitude " +
                                  std::to_string(first.altitude_m) + " m; allowed: 0.." +
                                  std::to_string(tables_.params.thickness_m) + " m)");
    const runtime_cpp::SkylutAerialBlock block =
        runtime_cpp::make_aerial_block(aerial_shape_, first.altitude_m, first.mu_s,
                                       runtime_cpp::aerial_blocks(tables_.params.scattering_has_multiple > 0.5f));
    if (!aerial_texture_ || std::memcmp(&block, &aerial_block_, sizeof block) != 0)
      build_aerial(block, options.repetitions, run);
    frame_buffers.push_back({10, vulkan::BufferKind::uniform, bytes_of(&aerial_block_, 1), false});
  }
  const std::size_t n = queries.size();
  std::vector<float> packed(n * 8, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const SkyQuery& q = queries[i];
    float* p = &packed[i * 8];
    p[0] = q.altitude_m, p[1] = q.mu, p[2] = q.mu_s, p[3] = q.nu, p[4] = q.distance_m;
    if (options.method == Method::irradiance)
      p[4] = q.ground_albedo[0], p[5] = q.ground_albedo[1], p[6] = q.ground_albedo[2],
      p[7] = static_cast<float>(q.irradiance_slot);
  }
  const int flags = (options.sun_disc ? 1 : 0) | (options.radiance_only ? 2 : 0);
  const std::int32_t job[4] = {static_cast<std::int32_t>(n), options.view_steps, options.light_steps, flags};
  const std::size_t out_vec4 = options.radiance_only ? 1 : 4;
  std::vector<vulkan::Buffer> buffers(4);
  buffers[0] = {0, vulkan::BufferKind::uniform, bytes_of(&tables_.params, 1), false};
  buffers[1] = {4, vulkan::BufferKind::uniform, bytes_of(job, 4), false};
  buffers[2] = {5, vulkan::BufferKind::storage, bytes_of(packed.data(), packed.size()), false};
  buffers[3] = {6, vulkan::BufferKind::storage, std::vector<std::byte>(n * out_vec4 * 16), true};
  std::vector<vulkan::Texture> textures = textures_;
  if (options.method == Method::skyview) textures.push_back(*skyview_texture_);
  if (options.method == Method::aerial) textures.push_back(*aerial_texture_);
  buffers.insert(buffers.end(), frame_buffers.begin(), frame_buffers.end());
  const auto groups = static_cast<std::uint32_t>((n + 63) / 64);
  run.timing = context_.run(program(options.method, options.compensated_ground), textures, buffers, groups, 1, 1,
                            std::max(options.repetitions, 1));
  const auto* out = reinterpret_cast<const float*>(buffers[3].data.data());
  run.results.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    SkyResult& r = run.results[i];
    const float* o = out + i * out_vec4 * 4;
    if (options.radiance_only) {
      r.radiance = {o[0], o[1], o[2]};
      continue;
    }
    r.transmittance = {o[0], o[1], o[2]};
    r.hits_ground = o[3] > 0.5f;
    r.radiance = {o[4], o[5], o[6]};
    r.rayleigh = {o[8], o[9], o[10]};
    r.mie = {o[12], o[13], o[14]};
  }
  return run;
}

}  // namespace skylut::render
