// Owns the Vulkan objects one run() creates and destroys them in reverse order of creation,
// on return and on every error path alike. A handle is registered right after its vkCreate*
// succeeds, so nothing created is ever left behind by an exception.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

namespace skylut::vulkan::detail {

class ResourceScope {
 public:
  explicit ResourceScope(VkDevice device) : device_(device) {}
  ~ResourceScope() {
    for (auto it = cleanups_.rbegin(); it != cleanups_.rend(); ++it) (*it)();
  }
  ResourceScope(const ResourceScope&) = delete;
  ResourceScope& operator=(const ResourceScope&) = delete;

  // `destroy` is vkDestroyBuffer, vkFreeMemory, ...: all share this signature.
  template <typename Handle>
  Handle add(Handle handle, void (*destroy)(VkDevice, Handle, const VkAllocationCallbacks*)) {
    const VkDevice device = device_;
    try {
      cleanups_.emplace_back([device, handle, destroy] { destroy(device, handle, nullptr); });
    } catch (...) {
      destroy(device, handle, nullptr);
      throw;
    }
    return handle;
  }

  // After a fence timeout the device may still use these objects: destroying them would be
  // undefined behaviour, leaking them is not. The context should be discarded afterwards.
  void leak() { cleanups_.clear(); }

 private:
  VkDevice device_;
  std::vector<std::function<void()>> cleanups_;
};

}  // namespace skylut::vulkan::detail
