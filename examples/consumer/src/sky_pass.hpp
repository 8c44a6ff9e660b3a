// The consumer's GPU side: the baked tables as the runtime samples them (docs/glsl_api.md
// "What the engine uploads"), its own compute shader compiled against the installed GLSL
// runtime, one dispatch, the image read back. skylut::vulkan stands in for the engine's own
// Vulkan code: the textures, samplers and uniform block it creates are the ones an engine
// creates (RGBA32F, linear, clamp to edge, no mipmaps; the 208-byte block as it is).
#pragma once

#include <filesystem>
#include <vector>

#include "camera.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace consumer {

struct ShaderFiles {
  std::filesystem::path glsl_dir;  // the installed share/skylut/glsl (holds skylut.glsl)
  std::filesystem::path shader;    // sky.comp
};

// RGBA radiance (E/sr) per pixel, row 0 at the top; alpha 1 where a pixel has a ray.
std::vector<float> render_sky(skylut::vulkan::ComputeContext& context, const skylut::runtime_cpp::EngineTables& tables,
                              const ShaderFiles& files, const Camera& camera, const Sun& sun);

}  // namespace consumer
