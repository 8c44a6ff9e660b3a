// ComputeContext::run(): argument checks, pipeline and descriptor set from the given
// resources, one command buffer with `repetitions` timestamped dispatches, read-back.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "command_submit.hpp"
#include "context_state.hpp"
#include "gpu_memory.hpp"
#include "resource_scope.hpp"
#include "skylut/accuracy/median.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"
#include "texture_upload.hpp"
#include "vk_check.hpp"

namespace skylut::vulkan {
namespace {

using detail::check;

constexpr std::uint32_t kSpirvMagic = 0x07230203;

std::string buffer_label(const Buffer& b) {
  return std::string(b.kind == BufferKind::uniform ? "uniform" : "storage") +
         " buffer at binding " + std::to_string(b.binding);
}

void validate(const ComputeContext::State& s, const std::vector<std::uint32_t>& spirv,
              const std::vector<Texture>& textures, const std::vector<Buffer>& buffers,
              const std::uint32_t groups[3], int repetitions) {
  if (spirv.empty() || spirv[0] != kSpirvMagic)
    throw VulkanError("run: the shader is not SPIR-V (empty or wrong magic number)");
  if (repetitions < 1) throw VulkanError("run: repetitions must be >= 1");
  const VkPhysicalDeviceLimits& lim = s.properties.limits;
  for (int i = 0; i < 3; ++i) {
    if (groups[i] == 0 || groups[i] > lim.maxComputeWorkGroupCount[i])
      throw VulkanError("run: group count " + std::string(1, "xyz"[i]) + " = " +
                        std::to_string(groups[i]) + " is outside 1.." +
                        std::to_string(lim.maxComputeWorkGroupCount[i]));
  }
  std::set<std::uint32_t> bindings;
  for (const Texture& t : textures)
    if (!bindings.insert(t.binding).second)
      throw VulkanError("run: binding " + std::to_string(t.binding) + " is used twice");
  std::uint32_t uniforms = 0, storages = 0;
  for (const Buffer& b : buffers) {
    if (!bindings.insert(b.binding).second)
      throw VulkanError("run: binding " + std::to_string(b.binding) + " is used twice");
    if (b.data.empty()) throw VulkanError("run: " + buffer_label(b) + " is empty");
    const std::uint32_t range =
        b.kind == BufferKind::uniform ? lim.maxUniformBufferRange : lim.maxStorageBufferRange;
    if (b.data.size() > range)
      throw VulkanError("run: " + buffer_label(b) + " holds " + std::to_string(b.data.size()) +
                        " bytes, the device's limit is " + std::to_string(range));
    (b.kind == BufferKind::uniform ? uniforms : storages) += 1;
  }
  if (textures.size() > std::min(lim.maxPerStageDescriptorSamplers, lim.maxPerStageDescriptorSampledImages) ||
      uniforms > lim.maxPerStageDescriptorUniformBuffers || storages > lim.maxPerStageDescriptorStorageBuffers)
    throw VulkanError("run: more textures or buffers than the device binds in one stage");
  detail::validate_textures(s, textures);
}


VkDescriptorType descriptor_type(BufferKind kind) {
  return kind == BufferKind::uniform ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                     : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

struct Pipeline {
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
};

Pipeline create_pipeline(const ComputeContext::State& s, detail::ResourceScope& scope,
                         const std::vector<std::uint32_t>& spirv,
                         const std::vector<Texture>& textures, const std::vector<Buffer>& buffers) {
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (const Texture& t : textures)
    bindings.push_back({t.binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                        VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  for (const Buffer& b : buffers)
    bindings.push_back({b.binding, descriptor_type(b.kind), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});

  Pipeline p;
  VkDescriptorSetLayoutCreateInfo set_info{};
  set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  set_info.bindingCount = static_cast<std::uint32_t>(bindings.size());
  set_info.pBindings = bindings.data();
  check(vkCreateDescriptorSetLayout(s.device, &set_info, nullptr, &p.set_layout),
        "vkCreateDescriptorSetLayout");
  scope.add(p.set_layout, vkDestroyDescriptorSetLayout);

  VkPipelineLayoutCreateInfo layout_info{};
  layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &p.set_layout;
  check(vkCreatePipelineLayout(s.device, &layout_info, nullptr, &p.layout), "vkCreatePipelineLayout");
  scope.add(p.layout, vkDestroyPipelineLayout);

  VkShaderModuleCreateInfo module_info{};
  module_info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  module_info.codeSize = spirv.size() * sizeof(std::uint32_t);  // bytes
  module_info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(s.device, &module_info, nullptr, &module), "vkCreateShaderModule");
  scope.add(module, vkDestroyShaderModule);

  VkComputePipelineCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.layout = p.layout;
  check(vkCreateComputePipelines(s.device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline),
        "vkCreateComputePipelines");
  scope.add(p.pipeline, vkDestroyPipeline);
  return p;
}

VkDescriptorSet create_descriptor_set(const ComputeContext::State& s, detail::ResourceScope& scope,
                                      VkDescriptorSetLayout layout,
                                      const std::vector<Texture>& textures,
                                      const std::vector<detail::UploadedTexture>& uploaded,
                                      const std::vector<Buffer>& buffers,
                                      const std::vector<detail::HostBuffer>& gpu_buffers) {
  std::vector<VkDescriptorPoolSize> sizes;
  auto count = [&](VkDescriptorType type, std::size_t n) {
    if (n > 0) sizes.push_back({type, static_cast<std::uint32_t>(n)});
  };
  count(VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, textures.size());
  count(VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
        std::count_if(buffers.begin(), buffers.end(), [](const Buffer& b) { return b.kind == BufferKind::uniform; }));
  count(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
        std::count_if(buffers.begin(), buffers.end(), [](const Buffer& b) { return b.kind == BufferKind::storage; }));
  // A pool needs at least one size entry even for a shader that binds nothing.
  if (sizes.empty()) sizes.push_back({VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1});

  VkDescriptorPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
  pool_info.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(s.device, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
  scope.add(pool, vkDestroyDescriptorPool);

  VkDescriptorSetAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vkAllocateDescriptorSets(s.device, &alloc, &set), "vkAllocateDescriptorSets");

  // Sized up front and never resized: the writes point into these vectors.
  std::vector<VkDescriptorImageInfo> images(textures.size());
  std::vector<VkDescriptorBufferInfo> buffer_infos(buffers.size());
  std::vector<VkWriteDescriptorSet> writes;
  for (std::size_t i = 0; i < textures.size(); ++i) {
    images[i] = {uploaded[i].sampler, uploaded[i].view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet w{};
    w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w.dstSet = set;
    w.dstBinding = textures[i].binding;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w.pImageInfo = &images[i];
    writes.push_back(w);
  }
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    buffer_infos[i] = {gpu_buffers[i].buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{};
    w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w.dstSet = set;
    w.dstBinding = buffers[i].binding;
    w.descriptorCount = 1;
    w.descriptorType = descriptor_type(buffers[i].kind);
    w.pBufferInfo = &buffer_infos[i];
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(s.device, static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
  return set;
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) {
  VkMemoryBarrier b{};
  b.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  b.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, dst_stage, 0, 1, &b, 0, nullptr,
                       0, nullptr);
}

}  // namespace

DispatchResult ComputeContext::run(const std::vector<std::uint32_t>& spirv,
                                   const std::vector<Texture>& textures, std::vector<Buffer>& buffers,
                                   std::uint32_t group_count_x, std::uint32_t group_count_y,
                                   std::uint32_t group_count_z, int repetitions) {
  if (!state_) throw VulkanError("run: this ComputeContext was moved from");
  const State& s = *state_;
  const std::uint32_t groups[3] = {group_count_x, group_count_y, group_count_z};
  validate(s, spirv, textures, buffers, groups, repetitions);
  const auto reps = static_cast<std::uint32_t>(repetitions);

  detail::ResourceScope scope(s.device);
  const Pipeline p = create_pipeline(s, scope, spirv, textures, buffers);

  std::vector<detail::HostBuffer> gpu_buffers;
  for (const Buffer& b : buffers) {
    const VkBufferUsageFlags usage = b.kind == BufferKind::uniform ? VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT
                                                                    : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    gpu_buffers.push_back(detail::create_host_buffer(s, scope, b.data.size(), usage));
    // Host writes before vkQueueSubmit are visible to the device without a barrier.
    std::memcpy(gpu_buffers.back().mapped, b.data.data(), b.data.size());
  }

  const VkCommandPool pool = detail::create_command_pool(s, scope);
  const auto uploaded = detail::upload_textures(s, scope, pool, textures);
  const VkDescriptorSet set =
      create_descriptor_set(s, scope, p.set_layout, textures, uploaded, buffers, gpu_buffers);

  VkQueryPool queries = VK_NULL_HANDLE;
  const bool timed = has_timestamps();
  if (timed) {
    VkQueryPoolCreateInfo q{};
    q.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    q.queryType = VK_QUERY_TYPE_TIMESTAMP;
    q.queryCount = 2 * reps;
    check(vkCreateQueryPool(s.device, &q, nullptr, &queries), "vkCreateQueryPool");
    scope.add(queries, vkDestroyQueryPool);
  }

  const VkCommandBuffer cmd = detail::begin_command_buffer(s, pool);
  if (timed) vkCmdResetQueryPool(cmd, queries, 0, 2 * reps);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
  for (std::uint32_t r = 0; r < reps; ++r) {
    if (r > 0)
      memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                     VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    // The start stamp waits for earlier compute work (COMPUTE_SHADER stage), so one
    // repetition's time does not include the previous one's tail.
    if (timed) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries, 2 * r);
    vkCmdDispatch(cmd, group_count_x, group_count_y, group_count_z);
    if (timed) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries, 2 * r + 1);
  }
  // A fence makes device writes available but not visible to the host: this barrier does.
  memory_barrier(cmd, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);

  const auto start = std::chrono::steady_clock::now();
  detail::submit_and_wait(s, scope, cmd, "compute dispatch");
  const auto stop = std::chrono::steady_clock::now();

  DispatchResult result;
  result.wall_ms = std::chrono::duration<double, std::milli>(stop - start).count();
  if (timed) {
    std::vector<std::uint64_t> stamps(2 * reps);
    check(vkGetQueryPoolResults(s.device, queries, 0, 2 * reps, stamps.size() * sizeof(std::uint64_t),
                                stamps.data(), sizeof(std::uint64_t),
                                VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
          "vkGetQueryPoolResults");
    // Only timestampValidBits of each stamp count; the difference wraps within them.
    const std::uint64_t mask =
        s.timestamp_valid_bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << s.timestamp_valid_bits) - 1;
    const double ns_per_tick = s.properties.limits.timestampPeriod;
    for (std::uint32_t r = 0; r < reps; ++r) {
      const std::uint64_t ticks = (stamps[2 * r + 1] - stamps[2 * r]) & mask;
      result.gpu_ms.push_back(static_cast<double>(ticks) * ns_per_tick * 1e-6);
    }
    result.gpu_ms_median = accuracy::median(result.gpu_ms);
  }
  for (std::size_t i = 0; i < buffers.size(); ++i)
    if (buffers[i].read_back)
      std::memcpy(buffers[i].data.data(), gpu_buffers[i].mapped, buffers[i].data.size());
  return result;
}

}  // namespace skylut::vulkan
