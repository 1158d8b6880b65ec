// The GPU filter passes' kernels (shaders/conv_*.comp, log_*.comp, log4x_*.comp, upsample4x.comp,
// declared in filter_gpu.cpp) with their push constants, and the dispatch shapes shared by
// gaussian_blur_gpu.cpp, log_filter_gpu.cpp and segment/outline_inputs_gpu.cpp.
#pragma once

#include <cstdint>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/kernel.hpp"
#include "celkit/ops/filter_kernels.hpp"

namespace celkit::ops::filter_gpu {

using ops::kLog4xStreamTaps;
using ops::kStreamColumnRadius;

// conv_rows, conv_cols, log_rows, log_cols: separable filter passes.
// Small kernels travel in the push constants (inline_weights = 1): on lavapipe a weight read from a
// buffer inside the tap loop is a per-lane loop with bounds checks, a push constant one scalar load
// (about 20-50% of a pass); on GPUs push constants are the fastest uniform data too. 128 bytes is the
// guaranteed minimum (and lavapipe's maximum). Larger kernels read the weights buffer.
//   conv_*: w[i] = weight at offset i (symmetric half), radius <= kInlineGaussianRadius.
//   log_*:  w[i] = smooth weight at offset i, w[26], w[27] = alpha, beta with second = smooth *
//           (alpha i^2 + beta) (the form of d in filter_kernels.hpp), radius <= kInlineLogRadius.
struct FilterPush {
    std::int32_t width, height, radius;
    std::int32_t inline_weights;
    float w[28];
};
static_assert(sizeof(FilterPush) == 128);
inline constexpr int kInlineGaussianRadius = 27;
inline constexpr int kInlineLogRadius = 25;

// Rows passes: one invocation per 32 consecutive outputs of one row (ROW_BLOCK in common.glsl), stored
// as vec4s into intermediates whose rows are padded to whole vec4s.
inline constexpr std::uint32_t kRowOutputsPerInvocation = 32;
// Column passes: conv_cols and log_cols stream down one column per invocation for radius <=
// kStreamColumnRadius (STREAM_TAPS in common.glsl; rows per invocation from the dispatch's y extent);
// the *_wide passes take any radius, one invocation per 16 rows of a column (COL_BLOCK).
inline constexpr std::uint32_t kColOutputsPerInvocation = 16;

// log4x_rows, log4x_cols: the 4x LoG with the bilinear upsampling folded into polyphase taps
// (Polyphase4 in ops/filter_kernels.hpp); taps buffer of vec4s: [m] = phases 0-3 of the smooth kernel
// at tap m, [count + m] = the second-derivative kernel's. The rows pass writes smooth_x and second_x at
// input-row resolution (4W x rows), the column pass the dense rows of a band of input rows.
struct Log4xRowsPush {
    std::int32_t width, height;  // input image
    std::int32_t lo, count;      // taps lo .. lo + count - 1
    std::int32_t row0, rows;     // input rows row0 .. row0 + rows - 1
    std::int32_t stride_rows;    // rows per plane of the outputs
    std::int32_t pad0;
};
static_assert(sizeof(Log4xRowsPush) == 32);
struct Log4xColsPush {
    std::int32_t width, height;
    std::int32_t lo, count;
    std::int32_t src_row0, stride_rows;  // rows-pass outputs: row r = input row src_row0 + r
    std::int32_t band_row0, band_rows;   // input rows whose dense rows are written
    std::int32_t dst_base;               // vec4 index of dense row 4 band_row0 in the bound dst range
    std::int32_t channel;
    std::int32_t src_rows;  // rows the rows pass wrote
    std::int32_t pad0;
};
static_assert(sizeof(Log4xColsPush) == 48);
// vec4s of a dense row per log4x_rows invocation (UP_BLOCK). log4x_cols streams up to kLog4xStreamTaps
// taps (MAX_TAPS; rows per invocation from the dispatch), log4x_cols_wide takes any count with
// kLog4xWideColBlock input rows (4x as many dense rows) per invocation (DN_BLOCK).
inline constexpr std::uint32_t kLog4xRowBlock = 32;
inline constexpr std::uint32_t kLog4xWideColBlock = 8;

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

using FilterKernel = gpu::TypedKernel<FilterPush>;
extern const FilterKernel conv_rows;       // src, dst (padded rows), weights[2r+1]
extern const FilterKernel conv_cols;       // src (padded rows), dst, weights (radius <= kStreamColumnRadius)
extern const FilterKernel conv_cols_wide;  // src (padded rows), dst, weights[2r+1]
extern const FilterKernel log_rows;        // src, smooth, second (padded rows), weights[2(2r+1)]
extern const FilterKernel log_cols;        // smooth, second (padded rows), dst, weights (radius <= 8)
extern const FilterKernel log_cols_wide;   // smooth, second (padded rows), dst, weights[2(2r+1)]
extern const gpu::TypedKernel<UpsamplePush> upsample4x;       // src (W x H), dst (4W x 4H)
extern const gpu::TypedKernel<Log4xRowsPush> log4x_rows;      // src (W x H), smooth, second (4W x rows), taps
extern const gpu::TypedKernel<Log4xColsPush> log4x_cols;      // smooth, second, dst (a band's dense rows), taps (<= 16)
extern const gpu::TypedKernel<Log4xColsPush> log4x_cols_wide;  // same, any count
extern const gpu::TypedKernel<MaskPush> log_negative_mask;    // response, packed bytes

}  // namespace celkit::ops::filter_gpu

namespace celkit::ops::detail {

// Width of the filters' intermediate images: rows padded to whole vec4s (padded_vec4s in common.glsl),
// so the rows passes store vec4s.
inline int padded_width(int width)
{
    return (width + 3) / 4 * 4;
}

// Rows each invocation of a streaming column pass covers (the shader derives it from the dispatch):
// the device's DeviceQuirks::stream_column_rows.
inline std::uint32_t stream_rows(const gpu::DeviceCaps& caps)
{
    return caps.quirks.stream_column_rows;
}

// Invocations along y that cover `rows` rows in runs of stream_rows.
inline std::uint32_t stream_invocations(const gpu::DeviceCaps& caps, int rows)
{
    const std::uint32_t run = stream_rows(caps);
    return (static_cast<std::uint32_t>(rows) + run - 1) / run;
}

}  // namespace celkit::ops::detail
