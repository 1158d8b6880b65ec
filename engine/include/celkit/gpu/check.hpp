// VkResult checking: CELKIT_VK_CHECK turns a failed call into a typed VulkanError carrying the call,
// file, line and the VkResult's name. Never exits.
#pragma once

#include <vulkan/vulkan.h>

#include <string>

#include "celkit/core/error.hpp"

namespace celkit::gpu {

// No usable Vulkan (no loader, no device, missing feature): callers fall back to the CPU backend.
class VulkanUnavailable : public Error {
public:
    using Error::Error;
};

class VulkanError : public Error {
public:
    VulkanError(VkResult result, const char* call, const char* file, int line);
    VkResult result() const { return result_; }

private:
    VkResult result_;
};

const char* result_name(VkResult result);

}  // namespace celkit::gpu

#define CELKIT_VK_CHECK(call)                                                        \
    do {                                                                             \
        const VkResult celkit_vk_result_ = (call);                                   \
        if (celkit_vk_result_ != VK_SUCCESS)                                         \
            throw ::celkit::gpu::VulkanError(celkit_vk_result_, #call, __FILE__, __LINE__); \
    } while (0)
