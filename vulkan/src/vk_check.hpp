// VkResult -> VulkanError with the result's name (Debian's Vulkan headers ship no
// vk_enum_string_helper.h, so the names are spelled out in vk_check.cpp).
#pragma once

#include <string>

#include <vulkan/vulkan.h>

namespace skylut::vulkan::detail {

const char* result_name(VkResult result);

// Throws VulkanError("<what> failed: VK_ERROR_...") unless result is VK_SUCCESS.
void check(VkResult result, const std::string& what);

}  // namespace skylut::vulkan::detail
