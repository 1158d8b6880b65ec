// Pipeline creation from a KernelDecl (see kernel.hpp).
#include "celkit/gpu/kernel.hpp"

#include "celkit/gpu/context.hpp"

#include <algorithm>
#include <string>

#include "celkit/core/error.hpp"

namespace celkit::gpu {

namespace {

VkDescriptorType descriptor_type(BindingKind kind)
{
    switch (kind) {
        case BindingKind::storage_buffer:
            return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case BindingKind::storage_image:
            return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        case BindingKind::sampled_image:
            return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

}  // namespace

Kernel::Kernel(Context& context, const KernelDecl& decl) : device_(context.device()), decl_(decl)
{
    const auto& caps = context.caps();
    const auto& ls = decl.local_size;
    if (ls[0] * ls[1] * ls[2] > caps.max_workgroup_invocations || ls[0] > caps.max_workgroup_size[0] ||
        ls[1] > caps.max_workgroup_size[1] || ls[2] > caps.max_workgroup_size[2])
        throw Error(std::string("kernel ") + decl.name + ": workgroup size exceeds the device limits");
    try {
        VkShaderModuleCreateInfo module{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        module.codeSize = decl.spirv.size_bytes();
        module.pCode = decl.spirv.data();
        CELKIT_VK_CHECK(vkCreateShaderModule(device_, &module, nullptr, &module_));

        std::vector<VkDescriptorSetLayoutBinding> bindings;
        for (std::uint32_t i = 0; i < decl.bindings.size(); ++i)
            bindings.push_back({i, descriptor_type(decl.bindings[i]), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
        VkDescriptorSetLayoutCreateInfo set{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        set.bindingCount = static_cast<std::uint32_t>(bindings.size());
        set.pBindings = bindings.data();
        CELKIT_VK_CHECK(vkCreateDescriptorSetLayout(device_, &set, nullptr, &set_layout_));

        VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, decl.push_constant_size};
        VkPipelineLayoutCreateInfo layout{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        layout.setLayoutCount = 1;
        layout.pSetLayouts = &set_layout_;
        layout.pushConstantRangeCount = decl.push_constant_size ? 1 : 0;
        layout.pPushConstantRanges = &push;
        CELKIT_VK_CHECK(vkCreatePipelineLayout(device_, &layout, nullptr, &layout_));

        const std::array<std::uint32_t, 4> constants{ls[0], ls[1], ls[2], decl.variant};
        const std::array<VkSpecializationMapEntry, 4> entries{{{0, 0, 4}, {1, 4, 4}, {2, 8, 4}, {3, 12, 4}}};
        VkSpecializationInfo spec{4, entries.data(), sizeof(constants), constants.data()};
        VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        info.stage.module = module_;
        info.stage.pName = "main";
        info.stage.pSpecializationInfo = &spec;
        info.layout = layout_;
        CELKIT_VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_));
    } catch (...) {
        destroy();
        throw;
    }
}

Kernel::~Kernel()
{
    destroy();
}

void Kernel::destroy()
{
    if (pipeline_) vkDestroyPipeline(device_, pipeline_, nullptr);
    if (layout_) vkDestroyPipelineLayout(device_, layout_, nullptr);
    if (set_layout_) vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
    if (module_) vkDestroyShaderModule(device_, module_, nullptr);
    pipeline_ = VK_NULL_HANDLE;
    layout_ = VK_NULL_HANDLE;
    set_layout_ = VK_NULL_HANDLE;
    module_ = VK_NULL_HANDLE;
}

std::array<std::uint32_t, 3> groups_for(const KernelDecl& decl, std::uint32_t x, std::uint32_t y, std::uint32_t z,
                                        std::array<std::uint32_t, 3> per)
{
    const auto& ls = decl.local_size;
    auto div = [](std::uint32_t n, std::uint32_t d) { return (n + d - 1) / d; };
    return {div(x, ls[0] * per[0]), div(y, ls[1] * per[1]), div(z, ls[2] * per[2])};
}

std::array<std::uint32_t, 3> linear_groups(const KernelDecl& decl, std::uint64_t items, std::uint32_t per)
{
    const std::uint64_t per_group = std::uint64_t{decl.local_size[0]} * per;
    const std::uint64_t groups = std::max<std::uint64_t>(1, (items + per_group - 1) / per_group);
    constexpr std::uint64_t kMax = 65535;
    const std::uint64_t rows = (groups + kMax - 1) / kMax;
    if (rows > kMax) throw InvalidArgument("linear_groups: " + std::to_string(items) + " items exceed one dispatch");
    return {static_cast<std::uint32_t>((groups + rows - 1) / rows), static_cast<std::uint32_t>(rows), 1};
}

}  // namespace celkit::gpu
