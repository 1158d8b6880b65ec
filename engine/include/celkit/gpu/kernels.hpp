// Every compute kernel of celkit, declared once: binding list, push-constant layout (static_assert on
// its size, matching the shader's push_constant block) and workgroup size. SPIR-V is embedded at build
// time from shaders/<name>.comp.
#pragma once

#include <cstdint>

#include "celkit/gpu/kernel.hpp"

namespace celkit::gpu::kernels {

// conv_rows, conv_cols, log_rows, log_cols: separable filter passes.
struct FilterPush {
    std::int32_t width, height, radius, pad;
};
static_assert(sizeof(FilterPush) == 16);

// Rows passes: one invocation per 4 outputs (spaced by the workgroup width) of one row.
inline constexpr std::uint32_t kRowOutputsPerInvocation = 4;
// Column passes: one invocation per 4 consecutive rows of one column.
inline constexpr std::uint32_t kColOutputsPerInvocation = 4;

struct UpsamplePush {
    std::int32_t width, height;  // whole input
    std::int32_t row0, rows;     // input rows produced (a band)
};
static_assert(sizeof(UpsamplePush) == 16);

struct MaskPush {
    std::int32_t count;
    float threshold;
    std::int32_t pad0, pad1;
};
static_assert(sizeof(MaskPush) == 16);

extern const KernelDecl conv_rows;          // src, dst, weights[2r+1]
extern const KernelDecl conv_cols;          // src, dst, weights[2r+1]
extern const KernelDecl log_rows;           // src, smooth, second, weights[2(2r+1)]
extern const KernelDecl log_cols;           // smooth, second, dst, weights[2(2r+1)]
extern const KernelDecl upsample4x;         // src (W x H), dst (4W x 4H)
extern const KernelDecl log_negative_mask;  // response, packed bytes

}  // namespace celkit::gpu::kernels
