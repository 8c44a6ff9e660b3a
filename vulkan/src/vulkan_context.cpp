// ComputeContext::create(): instance, physical device choice, logical device with one compute
// queue. Everything that means "this machine cannot run Vulkan compute" becomes
// VulkanUnavailable, so that tests skip instead of failing.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "context_state.hpp"
#include "skylut/vulkan/vulkan_compute.hpp"
#include "vk_check.hpp"

namespace skylut::vulkan {
namespace {

using detail::check;

std::string version_string(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

// Lower is better: a real GPU wins over lavapipe when both are installed.
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

bool validation_requested() {
  const char* v = std::getenv("SKYLUT_VULKAN_VALIDATION");
  return v != nullptr && std::strcmp(v, "1") == 0;
}

bool layer_available(const char* name) {
  std::uint32_t count = 0;
  if (vkEnumerateInstanceLayerProperties(&count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkLayerProperties> layers(count);
  if (vkEnumerateInstanceLayerProperties(&count, layers.data()) != VK_SUCCESS) return false;
  return std::any_of(layers.begin(), layers.begin() + count,
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool device_has_extension(VkPhysicalDevice device, const char* name) {
  std::uint32_t count = 0;
  if (vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> exts(count);
  if (vkEnumerateDeviceExtensionProperties(device, nullptr, &count, exts.data()) != VK_SUCCESS) return false;
  return std::any_of(exts.begin(), exts.begin() + count, [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

void create_instance(ComputeContext::State& s) {
  std::uint32_t loader_version = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion(&loader_version) != VK_SUCCESS ||
      loader_version < VK_API_VERSION_1_1)
    throw VulkanUnavailable("the Vulkan loader supports only " + version_string(loader_version) +
                            ", 1.1 is needed");

  const char* validation_layer = "VK_LAYER_KHRONOS_validation";
  s.validation = validation_requested() && layer_available(validation_layer);

  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "skylut";
  app.pEngineName = "skylut_vulkan";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = s.validation ? 1u : 0u;
  info.ppEnabledLayerNames = s.validation ? &validation_layer : nullptr;
  const VkResult r = vkCreateInstance(&info, nullptr, &s.instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED ||
      r == VK_ERROR_LAYER_NOT_PRESENT || r == VK_ERROR_EXTENSION_NOT_PRESENT) {
    s.instance = VK_NULL_HANDLE;
    throw VulkanUnavailable(std::string("vkCreateInstance failed: ") + detail::result_name(r) +
                            " (no Vulkan driver installed?)");
  }
  check(r, "vkCreateInstance");
}

struct Candidate {
  VkPhysicalDevice device = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  std::uint32_t timestamp_bits = 0;
  VkPhysicalDeviceProperties properties{};
};

// The compute queue family of `device`: one with timestamps if any, else the first.
bool compute_family(VkPhysicalDevice device, Candidate& out) {
  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  bool found = false;
  for (std::uint32_t i = 0; i < count; ++i) {
    if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) == 0 || families[i].queueCount == 0) continue;
    if (!found || (out.timestamp_bits == 0 && families[i].timestampValidBits > 0)) {
      out.family = i;
      out.timestamp_bits = families[i].timestampValidBits;
      found = true;
    }
  }
  return found;
}

Candidate choose_device(VkInstance instance) {
  std::uint32_t count = 0;
  // An ICD whose hardware is absent (e.g. only the Intel driver, no Intel GPU) fails here with
  // VK_ERROR_INITIALIZATION_FAILED: that is "no device", not a bug.
  const VkResult r = vkEnumeratePhysicalDevices(instance, &count, nullptr);
  if (r == VK_ERROR_INITIALIZATION_FAILED)
    throw VulkanUnavailable("vkEnumeratePhysicalDevices failed: VK_ERROR_INITIALIZATION_FAILED "
                            "(driver installed, device absent?)");
  check(r, "vkEnumeratePhysicalDevices");
  if (count == 0) throw VulkanUnavailable("no Vulkan physical device");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(instance, &count, devices.data()), "vkEnumeratePhysicalDevices");

  Candidate best;
  std::string rejected;
  for (std::uint32_t i = 0; i < count; ++i) {
    Candidate c;
    c.device = devices[i];
    vkGetPhysicalDeviceProperties(c.device, &c.properties);
    const std::string label = c.properties.deviceName;
    if (c.properties.apiVersion < VK_API_VERSION_1_1) {
      rejected += " " + label + " (Vulkan " + version_string(c.properties.apiVersion) + ")";
      continue;
    }
    if (!compute_family(c.device, c)) {
      rejected += " " + label + " (no compute queue)";
      continue;
    }
    if (best.device == VK_NULL_HANDLE ||
        type_rank(c.properties.deviceType) < type_rank(best.properties.deviceType))
      best = c;
  }
  if (best.device == VK_NULL_HANDLE)
    throw VulkanUnavailable("no Vulkan 1.1 device with a compute queue:" + rejected);
  return best;
}

void read_driver_properties(ComputeContext::State& s) {
  // VkPhysicalDeviceDriverProperties is core only from 1.2 and we ask for 1.1: use it through
  // VK_KHR_driver_properties, which lavapipe and the big GPU drivers have.
  if (!device_has_extension(s.physical_device, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME)) return;
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  VkPhysicalDeviceProperties2 props{};
  props.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  props.pNext = &driver;
  vkGetPhysicalDeviceProperties2(s.physical_device, &props);
  s.driver_name = driver.driverName;
  s.driver_details = driver.driverInfo;
}

void create_device(ComputeContext::State& s) {
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{};
  queue.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queue.queueFamilyIndex = s.queue_family;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  check(vkCreateDevice(s.physical_device, &info, nullptr, &s.device), "vkCreateDevice");
  vkGetDeviceQueue(s.device, s.queue_family, 0, &s.queue);
}

}  // namespace

ComputeContext ComputeContext::create() {
  auto s = std::make_unique<State>();
  create_instance(*s);
  const Candidate c = choose_device(s->instance);
  s->physical_device = c.device;
  s->queue_family = c.family;
  s->timestamp_valid_bits = c.timestamp_bits;
  s->properties = c.properties;
  vkGetPhysicalDeviceMemoryProperties(s->physical_device, &s->memory);
  read_driver_properties(*s);
  create_device(*s);
  return ComputeContext(std::move(s));
}

ComputeContext::ComputeContext(std::unique_ptr<State> state) : state_(std::move(state)) {}
ComputeContext::~ComputeContext() = default;
ComputeContext::ComputeContext(ComputeContext&&) noexcept = default;
ComputeContext& ComputeContext::operator=(ComputeContext&&) noexcept = default;

std::string ComputeContext::device_name() const {
  return state_ ? state_->properties.deviceName : std::string();
}

std::string ComputeContext::driver_info() const {
  if (!state_) return {};
  const State& s = *state_;
  std::string out = std::string(s.properties.deviceName) + ", " + type_name(s.properties.deviceType) +
                    ", Vulkan " + version_string(s.properties.apiVersion);
  if (!s.driver_name.empty()) out += ", driver " + s.driver_name + " " + s.driver_details;
  else out += ", driver version " + std::to_string(s.properties.driverVersion);
  if (s.validation) out += ", validation layer on";
  return out;
}

bool ComputeContext::is_cpu_device() const {
  return state_ && state_->properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
}

bool ComputeContext::has_timestamps() const {
  return state_ && state_->timestamp_valid_bits > 0 && state_->properties.limits.timestampPeriod > 0;
}

}  // namespace skylut::vulkan
