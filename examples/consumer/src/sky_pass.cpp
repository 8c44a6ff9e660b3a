#include "sky_pass.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace consumer {
namespace {

namespace vulkan = skylut::vulkan;

// The shader's bindings (sky.comp).
constexpr std::uint32_t kParamsBinding = 0, kTransmittanceBinding = 1, kRayleighBinding = 2,
                        kMieBinding = 3, kViewBinding = 4, kRaysBinding = 5, kImageBinding = 6;
constexpr std::uint32_t kGroupSize = 8;  // local_size_x and _y

vulkan::Texture texture(std::uint32_t binding, const std::optional<skylut::runtime_cpp::EngineTexture>& t) {
  if (!t) throw std::runtime_error("the baked directory lacks a table the sky needs");
  vulkan::Texture out;
  out.binding = binding;
  out.is_3d = t->dimensions == 3;
  out.width = static_cast<std::uint32_t>(t->width);
  out.height = static_cast<std::uint32_t>(t->height);
  out.depth = static_cast<std::uint32_t>(t->depth);
  out.rgba = t->rgba;  // x fastest, then y, then z; row 0 first: uploaded as it is, no flip
  out.linear_filter = true;
  return out;
}

template <class T>
std::vector<std::byte> bytes_of(const T* data, std::size_t count) {
  std::vector<std::byte> out(sizeof(T) * count);
  std::memcpy(out.data(), data, out.size());
  return out;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::vector<float> render_sky(vulkan::ComputeContext& context, const skylut::runtime_cpp::EngineTables& tables,
                              const ShaderFiles& files, const Camera& camera, const Sun& sun) {
  if (!std::filesystem::exists(files.glsl_dir / "skylut.glsl"))
    throw std::runtime_error("no skylut.glsl in " + files.glsl_dir.string() + " (pass --glsl-dir)");
  // `#include "skylut.glsl"` resolves in the installed include tree.
  const std::vector<std::uint32_t> spirv =
      vulkan::compile_compute_shader(read_text(files.shader), files.shader.string(), {files.glsl_dir});

  const std::vector<vulkan::Texture> textures = {texture(kTransmittanceBinding, tables.transmittance),
                                             texture(kRayleighBinding, tables.scattering_rayleigh),
                                             texture(kMieBinding, tables.scattering_mie)};

  const std::size_t n = static_cast<std::size_t>(camera.width_px) * static_cast<std::size_t>(camera.height_px);
  std::vector<float> rays(n * 4);
  const std::vector<RayCosines> cosines = pixel_cosines(camera, sun);
  for (std::size_t i = 0; i < n; ++i) {
    rays[i * 4 + 0] = cosines[i].mu;
    rays[i * 4 + 1] = cosines[i].mu_s;
    rays[i * 4 + 2] = cosines[i].nu;
    rays[i * 4 + 3] = 1.0f;  // a pinhole gives every pixel a ray
  }
  // std140: an ivec4 then a vec4, 32 bytes. The altitude is rounded to float once, here.
  struct View {
    std::int32_t image_size[4];
    float camera[4];
  } view{{camera.width_px, camera.height_px, 0, 0}, {static_cast<float>(camera.altitude_m), 0, 0, 0}};
  static_assert(sizeof(View) == 32);

  std::vector<vulkan::Buffer> buffers(4);
  // The parameter block: its 208 bytes are the std140 layout of SkylutParams as they are.
  buffers[0] = {kParamsBinding, vulkan::BufferKind::uniform, bytes_of(&tables.params, 1), false};
  buffers[1] = {kViewBinding, vulkan::BufferKind::uniform, bytes_of(&view, 1), false};
  buffers[2] = {kRaysBinding, vulkan::BufferKind::storage, bytes_of(rays.data(), rays.size()), false};
  buffers[3] = {kImageBinding, vulkan::BufferKind::storage, std::vector<std::byte>(n * 4 * sizeof(float)), true};

  const auto groups = [](int px) { return (static_cast<std::uint32_t>(px) + kGroupSize - 1) / kGroupSize; };
  context.run(spirv, textures, buffers, groups(camera.width_px), groups(camera.height_px));

  std::vector<float> image(n * 4);
  std::memcpy(image.data(), buffers[3].data.data(), image.size() * sizeof(float));
  return image;
}

}  // namespace consumer
