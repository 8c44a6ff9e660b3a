// Memory type choice and allocation for the buffers and images of a run.
#include "gpu_memory.hpp"

#include <optional>
#include <string>

#include "vk_check.hpp"

namespace skylut::vulkan::detail {
namespace {

std::optional<std::uint32_t> find_memory_type(const VkPhysicalDeviceMemoryProperties& memory,
                                              std::uint32_t allowed_types,
                                              VkMemoryPropertyFlags required) {
  for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    if ((allowed_types & (1u << i)) != 0 &&
        (memory.memoryTypes[i].propertyFlags & required) == required)
      return i;
  }
  return std::nullopt;
}

VkDeviceMemory allocate(const ComputeContext::State& s, ResourceScope& scope,
                        const VkMemoryRequirements& req, std::uint32_t type) {
  VkMemoryAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  info.allocationSize = req.size;
  info.memoryTypeIndex = type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(s.device, &info, nullptr, &memory),
        "vkAllocateMemory (" + std::to_string(req.size) + " bytes)");
  return scope.add(memory, vkFreeMemory);
}

}  // namespace

HostBuffer create_host_buffer(const ComputeContext::State& s, ResourceScope& scope,
                              VkDeviceSize size, VkBufferUsageFlags usage) {
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  HostBuffer out;
  out.size = size;
  check(vkCreateBuffer(s.device, &info, nullptr, &out.buffer), "vkCreateBuffer");
  scope.add(out.buffer, vkDestroyBuffer);

  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(s.device, out.buffer, &req);
  const auto type = find_memory_type(
      s.memory, req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  if (!type) throw VulkanError("no host-visible, host-coherent memory type for a buffer");
  const VkDeviceMemory memory = allocate(s, scope, req, *type);
  check(vkBindBufferMemory(s.device, out.buffer, memory, 0), "vkBindBufferMemory");
  check(vkMapMemory(s.device, memory, 0, VK_WHOLE_SIZE, 0, &out.mapped), "vkMapMemory");
  return out;
}

void bind_image_memory(const ComputeContext::State& s, ResourceScope& scope, VkImage image) {
  VkMemoryRequirements req{};
  vkGetImageMemoryRequirements(s.device, image, &req);
  auto type = find_memory_type(s.memory, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (!type) type = find_memory_type(s.memory, req.memoryTypeBits, 0);
  if (!type) throw VulkanError("no memory type for an image");
  const VkDeviceMemory memory = allocate(s, scope, req, *type);
  check(vkBindImageMemory(s.device, image, memory, 0), "vkBindImageMemory");
}

}  // namespace skylut::vulkan::detail
