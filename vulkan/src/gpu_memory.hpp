// Buffers and images with their own memory (a run binds a handful of resources, so one
// allocation each stays far below maxMemoryAllocationCount and keeps the code obvious).
#pragma once

#include <cstdint>

#include <vulkan/vulkan.h>

#include "context_state.hpp"
#include "resource_scope.hpp"

namespace skylut::vulkan::detail {

// A buffer in host-visible, host-coherent memory, mapped for the buffer's lifetime (the
// mapping ends when the scope frees the memory). Coherent memory needs no flush/invalidate.
struct HostBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  void* mapped = nullptr;
  VkDeviceSize size = 0;  // bytes
};

HostBuffer create_host_buffer(const ComputeContext::State& s, ResourceScope& scope,
                              VkDeviceSize size, VkBufferUsageFlags usage);

// Allocates memory for `image` (device-local where such a type fits, else any that does) and
// binds it.
void bind_image_memory(const ComputeContext::State& s, ResourceScope& scope, VkImage image);

}  // namespace skylut::vulkan::detail
