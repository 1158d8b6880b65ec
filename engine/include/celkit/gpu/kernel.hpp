// A compute kernel: its declaration (name, embedded SPIR-V, bindings, push-constant size, workgroup
// size given to the shader as specialisation constants 0-2) and the pipeline built from it.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace celkit::gpu {

class Context;

enum class BindingKind { storage_buffer, storage_image, sampled_image };

struct KernelDecl {
    const char* name;
    std::span<const std::uint32_t> spirv;
    std::vector<BindingKind> bindings;  // binding i of set 0
    std::uint32_t push_constant_size;
    std::array<std::uint32_t, 3> local_size;
};

// Workgroup counts covering x*y*z items when each invocation covers `per_invocation` items per axis
// (rounded up: shaders bounds-check).
std::array<std::uint32_t, 3> groups_for(const KernelDecl& decl, std::uint32_t x, std::uint32_t y = 1,
                                        std::uint32_t z = 1, std::array<std::uint32_t, 3> per_invocation = {1, 1, 1});

class Kernel {
public:
    Kernel(Context& context, const KernelDecl& decl);
    ~Kernel();
    Kernel(const Kernel&) = delete;
    Kernel& operator=(const Kernel&) = delete;

    const KernelDecl& decl() const { return decl_; }
    VkPipeline pipeline() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    VkDescriptorSetLayout set_layout() const { return set_layout_; }

private:
    void destroy();
    VkDevice device_;
    const KernelDecl& decl_;
    VkShaderModule module_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace celkit::gpu
