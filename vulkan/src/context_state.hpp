// What a ComputeContext holds: the instance, the chosen physical device, the logical device
// and its compute queue, and the device facts run() needs (limits, memory types, timestamps).
#pragma once

#include <cstdint>
#include <string>

#include <vulkan/vulkan.h>

#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::vulkan {

struct ComputeContext::State {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;
  std::uint32_t timestamp_valid_bits = 0;  // of the queue family; 0: no timestamps
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memory{};
  std::string driver_name, driver_details;  // VkPhysicalDeviceDriverProperties, when known
  bool validation = false;                  // VK_LAYER_KHRONOS_validation enabled

  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  ~State() {
    if (device != VK_NULL_HANDLE) {
      vkDeviceWaitIdle(device);
      vkDestroyDevice(device, nullptr);
    }
    if (instance != VK_NULL_HANDLE) vkDestroyInstance(instance, nullptr);
  }
};

}  // namespace skylut::vulkan
