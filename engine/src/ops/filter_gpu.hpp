// Dispatch shapes shared by the GPU filter passes (gaussian_blur_gpu.cpp, log_filter_gpu.cpp).
#pragma once

#include <cstdint>

#include "celkit/gpu/context.hpp"

namespace celkit::ops::detail {

// Width of the filters' intermediate images: rows padded to whole vec4s (padded_vec4s in common.glsl),
// so the rows passes store vec4s.
inline int padded_width(int width)
{
    return (width + 3) / 4 * 4;
}

// Rows each invocation of a streaming column pass covers (the shader derives it from the dispatch).
// On a CPU implementation (lavapipe) every storage-buffer access is a loop over the SIMD lanes, so long
// runs that read each sample about once win (64 rows: 1.5x faster than 16 there); a GPU wants the
// invocations instead, and its caches absorb the window's re-reads.
inline std::uint32_t stream_rows(const gpu::DeviceCaps& caps)
{
    return caps.type == VK_PHYSICAL_DEVICE_TYPE_CPU ? 64u : 16u;
}

// Invocations along y that cover `rows` rows in runs of stream_rows.
inline std::uint32_t stream_invocations(const gpu::DeviceCaps& caps, int rows)
{
    const std::uint32_t run = stream_rows(caps);
    return (static_cast<std::uint32_t>(rows) + run - 1) / run;
}

}  // namespace celkit::ops::detail
