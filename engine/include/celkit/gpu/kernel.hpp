// A compute kernel: its declaration (name, embedded SPIR-V, bindings, push-constant size, workgroup
// size given to the shader as specialisation constants 0-2) and the pipeline built from it.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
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
    // Specialisation constant 3 (e.g. shaders/planar4.glsl's aligned variant): one declaration, one
    // pipeline, per value.
    std::uint32_t variant = 0;
};

// A declaration bound to its push-constant struct: Recorder::dispatch takes only that struct for it, so
// a kernel dispatched with another block of the same size no longer compiles. Operators declare their
// kernels this way, once, beside themselves (e.g. ops/laplace_kernels.cpp, ops/filter_gpu.cpp).
template <typename Push>
struct TypedKernel {
    static_assert(std::is_trivially_copyable_v<Push>);
    using push_type = Push;
    TypedKernel(const char* name, std::span<const std::uint32_t> spirv, std::vector<BindingKind> bindings,
                std::array<std::uint32_t, 3> local_size, std::uint32_t variant = 0)
        : decl{name, spirv, std::move(bindings), sizeof(Push), local_size, variant}
    {
    }
    KernelDecl decl;
};

// Workgroup counts covering x*y*z items when each invocation covers `per_invocation` items per axis
// (rounded up: shaders bounds-check).
std::array<std::uint32_t, 3> groups_for(const KernelDecl& decl, std::uint32_t x, std::uint32_t y = 1,
                                        std::uint32_t z = 1, std::array<std::uint32_t, 3> per_invocation = {1, 1, 1});
// Workgroup counts of a 1-D kernel (local size x only) covering `items` items, `per_invocation` per
// invocation, spread over y past the 65535 groups a dimension may hold: the shader's group index is
// gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x (shaders/planar4.glsl), bounds-checked.
std::array<std::uint32_t, 3> linear_groups(const KernelDecl& decl, std::uint64_t items,
                                           std::uint32_t per_invocation = 1);
template <typename Push>
std::array<std::uint32_t, 3> linear_groups(const TypedKernel<Push>& kernel, std::uint64_t items,
                                           std::uint32_t per_invocation = 1)
{
    return linear_groups(kernel.decl, items, per_invocation);
}
template <typename Push>
std::array<std::uint32_t, 3> groups_for(const TypedKernel<Push>& kernel, std::uint32_t x, std::uint32_t y = 1,
                                        std::uint32_t z = 1, std::array<std::uint32_t, 3> per_invocation = {1, 1, 1})
{
    return groups_for(kernel.decl, x, y, z, per_invocation);
}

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
