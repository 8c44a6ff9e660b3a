// Headless Vulkan compute for skylut: compile a GLSL compute shader with glslang (the library,
// no CLI) and run it over sampled RGBA32F textures and uniform/storage buffers, returning the
// buffers it wrote and its GPU time. Used to validate runtime_glsl/ on Vulkan (Mesa lavapipe
// where there is no GPU) and by `skylut render`. No window, no surface, no Vulkan headers here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace skylut::vulkan {

// No Vulkan driver (no ICD), no instance, or no physical device with a compute queue and
// Vulkan >= 1.1: callers (tests) skip. The message is one line saying which.
class VulkanUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Anything else that fails: a shader that does not compile (with glslang's full info log), a
// bad argument, an allocation, a VkResult other than VK_SUCCESS (named), a fence timeout.
class VulkanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// GLSL compute shader (any #version the source declares, normally 450; 450 if it declares
// none) -> SPIR-V 1.3 for Vulkan 1.1, entry point "main".
//
// `#include "file"` (GL_GOOGLE_include_directive, which is enabled for every shader) looks in
// the including file's directory first, then in include_dirs in order; `#include <file>` in
// include_dirs only. The top-level source's directory is the parent of `name` when that is an
// existing directory (pass the shader's path as its name to get it). Each entry of `defines`
// becomes one `#define` line after #version (glslang's preamble): "NAME", "NAME VALUE" or
// "NAME=VALUE". With warnings_as_errors, any warning in glslang's info logs or the SPIR-V
// builder's log is an error. The VulkanError message names `name` and carries the full log.
std::vector<std::uint32_t> compile_compute_shader(const std::string& source, const std::string& name,
                                                  const std::vector<std::filesystem::path>& include_dirs,
                                                  const std::vector<std::string>& defines = {},
                                                  bool warnings_as_errors = true);

// A sampled image: a combined image sampler at `binding` in descriptor set 0.
struct Texture {
  std::uint32_t binding = 0;
  std::uint32_t width = 1, height = 1, depth = 1;  // texels; depth > 1 or is_3d -> a 3D image
  bool is_3d = false;
  // width*height*depth*4 floats, x fastest, then y, then z (row y = 0 is texture coordinate
  // t = 0); VK_FORMAT_R32G32B32A32_SFLOAT.
  std::vector<float> rgba;
  // VK_FILTER_LINEAR or NEAREST; always CLAMP_TO_EDGE, normalized coordinates, one mip level.
  bool linear_filter = true;
};

enum class BufferKind { uniform, storage };

struct Buffer {
  std::uint32_t binding = 0;
  BufferKind kind = BufferKind::storage;
  std::vector<std::byte> data;  // initial contents; its size (bytes, > 0) is the buffer's size
  bool read_back = false;       // final contents copied back into `data` after the dispatches
};

struct DispatchResult {
  // Per dispatch, milliseconds, from timestamp queries (timestampPeriod); 0 and gpu_ms empty
  // when the queue has no timestamps.
  double gpu_ms_median = 0;
  std::vector<double> gpu_ms;  // every repetition, in order, milliseconds
  double wall_ms = 0;          // host wall time of all repetitions, submit to fence, milliseconds
};

class ComputeContext {
 public:
  // Creates an instance (Vulkan 1.1 API) and a device with one compute queue on the best
  // physical device that has one: discrete > integrated > virtual > CPU > other, so a real GPU
  // wins over lavapipe (VK_DRIVER_FILES / VK_ICD_FILENAMES still let a user force a driver).
  // SKYLUT_VULKAN_VALIDATION=1 enables VK_LAYER_KHRONOS_validation where it is installed.
  // Throws VulkanUnavailable with a one-line reason, VulkanError for other failures.
  static ComputeContext create();

  ~ComputeContext();
  ComputeContext(ComputeContext&&) noexcept;
  ComputeContext& operator=(ComputeContext&&) noexcept;
  ComputeContext(const ComputeContext&) = delete;
  ComputeContext& operator=(const ComputeContext&) = delete;

  std::string device_name() const;  // VkPhysicalDeviceProperties::deviceName
  // "llvmpipe (LLVM 15.0.6, 256 bits), CPU, Vulkan 1.3.230, driver llvmpipe Mesa 22.3.6 ..."
  std::string driver_info() const;
  bool is_cpu_device() const;         // VK_PHYSICAL_DEVICE_TYPE_CPU (lavapipe)
  bool has_timestamps() const;        // the compute queue writes timestamps

  // Runs `spirv` (entry "main") over group_count_x*y*z work groups, `repetitions` times: each
  // a separate timestamped dispatch in one command buffer, with a compute->compute memory
  // barrier between them (so a shader may read what the previous repetition wrote). Textures
  // are uploaded once (staging buffer, before the timed submission); textures and buffers are
  // bound in descriptor set 0 at their bindings, which must be distinct and must match what
  // the shader declares. Buffers with read_back get their final contents copied back. Every
  // Vulkan object it creates is destroyed before it returns or throws. Not thread-safe: one
  // run at a time per context.
  DispatchResult run(const std::vector<std::uint32_t>& spirv, const std::vector<Texture>& textures,
                     std::vector<Buffer>& buffers, std::uint32_t group_count_x,
                     std::uint32_t group_count_y = 1, std::uint32_t group_count_z = 1,
                     int repetitions = 1);

  struct State;  // Vulkan handles (src/context_state.hpp)

 private:
  explicit ComputeContext(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace skylut::vulkan
