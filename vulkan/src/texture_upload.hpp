// Textures of a run: RGBA32F images in device memory, filled once through a staging buffer,
// left in SHADER_READ_ONLY_OPTIMAL, each with its view and sampler.
#pragma once

#include <vector>

#include <vulkan/vulkan.h>

#include "context_state.hpp"
#include "resource_scope.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"

namespace skylut::vulkan::detail {

struct UploadedTexture {
  VkImageView view = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
};

// Checks each texture (size of rgba, extent limits, format features) and throws VulkanError
// naming the texture's binding before anything is created.
void validate_textures(const ComputeContext::State& s, const std::vector<Texture>& textures);

// Uploads every texture in one submission and waits for it; the results are in the order of
// `textures`.
std::vector<UploadedTexture> upload_textures(const ComputeContext::State& s, ResourceScope& scope,
                                             VkCommandPool pool,
                                             const std::vector<Texture>& textures);

}  // namespace skylut::vulkan::detail
