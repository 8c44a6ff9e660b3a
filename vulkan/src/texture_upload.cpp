// Image creation, staging copy with layout transitions (UNDEFINED -> TRANSFER_DST ->
// SHADER_READ_ONLY), views and samplers for the textures of a run.
#include "texture_upload.hpp"

#include <cstring>
#include <string>

#include "command_submit.hpp"
#include "gpu_memory.hpp"
#include "vk_check.hpp"

namespace skylut::vulkan::detail {
namespace {

constexpr VkFormat kFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkDeviceSize kTexelBytes = 4 * sizeof(float);

bool is_3d(const Texture& t) { return t.is_3d || t.depth > 1; }

std::string label(const Texture& t) { return "texture at binding " + std::to_string(t.binding); }

VkDeviceSize texel_count(const Texture& t) {
  return VkDeviceSize{t.width} * VkDeviceSize{t.height} * VkDeviceSize{t.depth};
}

VkImageType image_type(const Texture& t) { return is_3d(t) ? VK_IMAGE_TYPE_3D : VK_IMAGE_TYPE_2D; }

constexpr VkImageUsageFlags kUsage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;

void transition(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to,
                VkAccessFlags src_access, VkAccessFlags dst_access, VkPipelineStageFlags src_stage,
                VkPipelineStageFlags dst_stage) {
  VkImageMemoryBarrier b{};
  b.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace

void validate_textures(const ComputeContext::State& s, const std::vector<Texture>& textures) {
  if (textures.empty()) return;
  VkFormatProperties fp{};
  vkGetPhysicalDeviceFormatProperties(s.physical_device, kFormat, &fp);
  const VkFormatFeatureFlags features = fp.optimalTilingFeatures;
  if ((features & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT) == 0 ||
      (features & VK_FORMAT_FEATURE_TRANSFER_DST_BIT) == 0)
    throw VulkanError("VK_FORMAT_R32G32B32A32_SFLOAT cannot be a sampled, transfer-destination "
                      "optimal-tiling image on " + std::string(s.properties.deviceName));
  for (const Texture& t : textures) {
    if (t.width == 0 || t.height == 0 || t.depth == 0)
      throw VulkanError(label(t) + ": width, height and depth must be >= 1");
    if (t.rgba.size() != texel_count(t) * 4)
      throw VulkanError(label(t) + ": rgba holds " + std::to_string(t.rgba.size()) +
                        " floats, width*height*depth*4 = " + std::to_string(texel_count(t) * 4));
    if (t.linear_filter && (features & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) == 0)
      throw VulkanError(label(t) + ": VK_FORMAT_R32G32B32A32_SFLOAT has no linear filtering "
                        "(SAMPLED_IMAGE_FILTER_LINEAR) on " + std::string(s.properties.deviceName));
    VkImageFormatProperties ip{};
    const VkResult r = vkGetPhysicalDeviceImageFormatProperties(
        s.physical_device, kFormat, image_type(t), VK_IMAGE_TILING_OPTIMAL, kUsage, 0, &ip);
    if (r == VK_ERROR_FORMAT_NOT_SUPPORTED)
      throw VulkanError(label(t) + ": VK_FORMAT_R32G32B32A32_SFLOAT " +
                        (is_3d(t) ? "3D" : "2D") + " images are not supported");
    check(r, "vkGetPhysicalDeviceImageFormatProperties");
    if (t.width > ip.maxExtent.width || t.height > ip.maxExtent.height || t.depth > ip.maxExtent.depth)
      throw VulkanError(label(t) + ": " + std::to_string(t.width) + "x" + std::to_string(t.height) +
                        "x" + std::to_string(t.depth) + " exceeds the device's " +
                        std::to_string(ip.maxExtent.width) + "x" + std::to_string(ip.maxExtent.height) +
                        "x" + std::to_string(ip.maxExtent.depth));
  }
}

std::vector<UploadedTexture> upload_textures(const ComputeContext::State& s, ResourceScope& scope,
                                             VkCommandPool pool,
                                             const std::vector<Texture>& textures) {
  std::vector<UploadedTexture> out;
  if (textures.empty()) return out;

  // One staging buffer for all textures; every offset is a multiple of the 16-byte texel, as
  // vkCmdCopyBufferToImage requires.
  VkDeviceSize total = 0;
  for (const Texture& t : textures) total += texel_count(t) * kTexelBytes;
  const HostBuffer staging = create_host_buffer(s, scope, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);

  const VkCommandBuffer cmd = begin_command_buffer(s, pool);
  VkDeviceSize offset = 0;
  for (const Texture& t : textures) {
    const VkDeviceSize bytes = texel_count(t) * kTexelBytes;
    std::memcpy(static_cast<unsigned char*>(staging.mapped) + offset, t.rgba.data(), bytes);

    VkImageCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
    info.imageType = image_type(t);
    info.format = kFormat;
    info.extent = {t.width, t.height, t.depth};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = kUsage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage image = VK_NULL_HANDLE;
    check(vkCreateImage(s.device, &info, nullptr, &image), "vkCreateImage (" + label(t) + ")");
    scope.add(image, vkDestroyImage);
    bind_image_memory(s, scope, image);

    transition(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
               VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
               VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferImageCopy region{};
    region.bufferOffset = offset;
    region.bufferRowLength = 0;  // tightly packed: x fastest, then y, then z
    region.bufferImageHeight = 0;
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {t.width, t.height, t.depth};
    vkCmdCopyBufferToImage(cmd, staging.buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    // The dispatches come in a later submission on the same queue; submission order carries
    // this barrier's dependency over to them.
    transition(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
               VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
               VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    offset += bytes;

    VkImageViewCreateInfo view{};
    view.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
    view.image = image;
    view.viewType = is_3d(t) ? VK_IMAGE_VIEW_TYPE_3D : VK_IMAGE_VIEW_TYPE_2D;
    view.format = kFormat;
    view.components = {VK_COMPONENT_SWIZZLE_IDENTITY, VK_COMPONENT_SWIZZLE_IDENTITY,
                       VK_COMPONENT_SWIZZLE_IDENTITY, VK_COMPONENT_SWIZZLE_IDENTITY};
    view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    UploadedTexture u;
    check(vkCreateImageView(s.device, &view, nullptr, &u.view), "vkCreateImageView (" + label(t) + ")");
    scope.add(u.view, vkDestroyImageView);

    VkSamplerCreateInfo sampler{};
    sampler.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
    sampler.magFilter = sampler.minFilter = t.linear_filter ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sampler.addressModeU = sampler.addressModeV = sampler.addressModeW =
        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    sampler.minLod = 0.0f;
    sampler.maxLod = 0.0f;  // one level
    sampler.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    sampler.unnormalizedCoordinates = VK_FALSE;
    check(vkCreateSampler(s.device, &sampler, nullptr, &u.sampler), "vkCreateSampler (" + label(t) + ")");
    scope.add(u.sampler, vkDestroySampler);
    out.push_back(u);
  }
  submit_and_wait(s, scope, cmd, "texture upload");
  return out;
}

}  // namespace skylut::vulkan::detail
