// The host side of shaders/planar4.glsl: a kernel that runs four consecutive pixels of planar images
// (GpuImage) per lane, declared in its two variants. The aligned one (specialisation constant 3 set)
// moves each plane's four pixels in one vec4 access and needs the image width to be a multiple of 4;
// the general one takes any size. The buffers it binds hold whole vec4s (planar4_bytes, gpu_image.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "celkit/core/error.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/kernel.hpp"

namespace celkit::gpu {

// Lanes per workgroup: llvmpipe runs each workgroup as one task of its thread pool, and tasks of 64
// lanes cost it more in the pool's hand-over than in their work; a GPU is indifferent at 256.
inline constexpr std::uint32_t kPlanar4Lanes = 256;

// InvalidArgument unless `buffer` holds `elements` 32-bit values in whole vec4s (planar4_bytes), as a
// buffer a planar4 kernel reads four per lane must; `what` names it, e.g. "render: the label buffer".
inline void require_planar4(const Buffer& buffer, std::uint64_t elements, const std::string& what)
{
    const VkDeviceSize need = planar4_bytes(elements);
    if (buffer.size() < need)
        throw InvalidArgument(what + " holds " + std::to_string(buffer.size()) + " bytes, " + std::to_string(need) +
                              " needed (one 32-bit value per pixel, whole vec4s: gpu::planar4_bytes)");
}

template <typename Push>
struct Planar4Kernel {
    Planar4Kernel(const char* name, std::span<const std::uint32_t> spirv, const std::vector<BindingKind>& bindings)
        : general{name, spirv, bindings, {kPlanar4Lanes, 1, 1}, 0},
          aligned{name, spirv, bindings, {kPlanar4Lanes, 1, 1}, 1}
    {
    }
    // The variant for images `width` wide (or by the caller's own condition), and the workgroups
    // covering `pixels` of them (`pixels` / 4 lanes).
    const TypedKernel<Push>& variant(int width) const { return pick(width % 4 == 0); }
    const TypedKernel<Push>& pick(bool aligned_ok) const { return aligned_ok ? aligned : general; }
    std::array<std::uint32_t, 3> groups(std::uint64_t pixels) const { return linear_groups(general, pixels, 4); }

    TypedKernel<Push> general, aligned;
};

}  // namespace celkit::gpu
