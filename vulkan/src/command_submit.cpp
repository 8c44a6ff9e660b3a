// Command pool, command buffer and fence plumbing shared by the texture upload and the
// timed dispatches.
#include "command_submit.hpp"

#include "skylut/vulkan/vulkan_compute.hpp"
#include "vk_check.hpp"

namespace skylut::vulkan::detail {

VkCommandPool create_command_pool(const ComputeContext::State& s, ResourceScope& scope) {
  VkCommandPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  info.queueFamilyIndex = s.queue_family;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vkCreateCommandPool(s.device, &info, nullptr, &pool), "vkCreateCommandPool");
  return scope.add(pool, vkDestroyCommandPool);
}

VkCommandBuffer begin_command_buffer(const ComputeContext::State& s, VkCommandPool pool) {
  VkCommandBufferAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  alloc.commandPool = pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(s.device, &alloc, &cmd), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  return cmd;
}

void submit_and_wait(const ComputeContext::State& s, ResourceScope& scope, VkCommandBuffer cmd,
                     const std::string& what) {
  check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer (" + what + ")");
  VkFenceCreateInfo fence_info{};
  fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  VkFence fence = VK_NULL_HANDLE;
  check(vkCreateFence(s.device, &fence_info, nullptr, &fence), "vkCreateFence");
  scope.add(fence, vkDestroyFence);

  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  check(vkQueueSubmit(s.queue, 1, &submit, fence), "vkQueueSubmit (" + what + ")");
  const VkResult r = vkWaitForFences(s.device, 1, &fence, VK_TRUE, kFenceTimeoutNs);
  if (r == VK_TIMEOUT) {
    scope.leak();
    throw VulkanError(what + " did not finish within " +
                      std::to_string(kFenceTimeoutNs / 1'000'000'000ull) +
                      " s (VK_TIMEOUT); discard this ComputeContext");
  }
  check(r, "vkWaitForFences (" + what + ")");
}

}  // namespace skylut::vulkan::detail
