// One-shot command buffers: allocate, submit, wait on a fence with a timeout.
#pragma once

#include <cstdint>
#include <string>

#include <vulkan/vulkan.h>

#include "context_state.hpp"
#include "resource_scope.hpp"

namespace skylut::vulkan::detail {

// Generous: a large dispatch on lavapipe (2 CPU cores) takes seconds, a hung driver forever.
constexpr std::uint64_t kFenceTimeoutNs = 120'000'000'000ull;  // 120 s

VkCommandPool create_command_pool(const ComputeContext::State& s, ResourceScope& scope);

// Allocated from `pool` and already begun (ONE_TIME_SUBMIT); freed with the pool.
VkCommandBuffer begin_command_buffer(const ComputeContext::State& s, VkCommandPool pool);

// Ends `cmd`, submits it alone and waits. On a timeout the scope is leaked (the device may
// still use its objects) and VulkanError says so. `what` names the work in messages.
void submit_and_wait(const ComputeContext::State& s, ResourceScope& scope, VkCommandBuffer cmd,
                     const std::string& what);

}  // namespace skylut::vulkan::detail
