// Every compute kernel of celkit, declared once: binding list, push-constant layout (static_assert on
// its size, matching the shader's push_constant block) and workgroup size. SPIR-V is embedded at build
// time from shaders/<name>.comp.
#pragma once

#include <cstdint>

#include "celkit/gpu/kernel.hpp"

namespace celkit::gpu::kernels {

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
inline constexpr int kStreamColumnRadius = 8;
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
inline constexpr int kLog4xStreamTaps = 16;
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

// Segmentation outline inputs (segment/outline.hpp): pixels [first, first + count) of the band.
struct SegmentInputsPush {
    std::int32_t first, count;
    float threshold;
    std::int32_t stride;  // words per row of the 2-D dispatch grid
};
static_assert(sizeof(SegmentInputsPush) == 16);

struct CopyPush {
    std::int32_t count, row;  // vec4s to copy; invocations per row of the dispatch grid
};
static_assert(sizeof(CopyPush) == 8);

struct FmaPush {
    std::int32_t count, row, iters;  // invocations; per row of the dispatch grid; rounds of 8 vec4 FMAs
    float b;
};
static_assert(sizeof(FmaPush) == 16);

// Distance transforms (ops/distance.hpp, shaders/distance_*.comp).
struct DistancePush {
    std::int32_t width, height, flag, pad;  // flag: invert (columns), with_nearest (rows, signed)
};
static_assert(sizeof(DistancePush) == 16);
struct JfaPush {
    std::int32_t width, height, mode, step, invert, with_nearest, pad0, pad1;
};
static_assert(sizeof(JfaPush) == 32);

extern const KernelDecl conv_rows;          // src, dst (padded rows), weights[2r+1]
extern const KernelDecl conv_cols;          // src (padded rows), dst, weights (radius <= kStreamColumnRadius)
extern const KernelDecl conv_cols_wide;     // src (padded rows), dst, weights[2r+1]
extern const KernelDecl log_rows;           // src, smooth, second (padded rows), weights[2(2r+1)]
extern const KernelDecl log_cols;           // smooth, second (padded rows), dst, weights (radius <= 8)
extern const KernelDecl log_cols_wide;      // smooth, second (padded rows), dst, weights[2(2r+1)]
extern const KernelDecl upsample4x;         // src (W x H), dst (4W x 4H)
extern const KernelDecl log4x_rows;         // src (W x H), smooth, second (4W x rows), taps
extern const KernelDecl log4x_cols;         // smooth, second, dst (dense rows of a band), taps (count <= 16)
extern const KernelDecl log4x_cols_wide;    // same, any count
extern const KernelDecl log_negative_mask;  // response, packed bytes
extern const KernelDecl segment_outline_inputs;  // intensity, response -> sharpened, packed mask bytes
extern const KernelDecl copy_vec4;              // src -> dst (bandwidth yardstick of the benches)
extern const KernelDecl fma_vec4;               // -> dst (FMA-rate yardstick of `bench filters`)
extern const KernelDecl distance_columns;       // features -> nearest feature row per column (1 lane/column)
extern const KernelDecl distance_rows;          // near rows, scratch v, z -> distance, nearest (1 lane/row)
extern const KernelDecl distance_jfa;           // features, seeds in -> seeds out | distance, nearest
extern const KernelDecl distance_signed;        // features, inside distance/nearest -> signed (in place)

// Texture sampling (ops/texture_sample.hpp, shaders/texture_sample.comp).
struct TextureSamplePush {
    std::int32_t width, height, label, pad0;
    std::int32_t x0, y0, x1, y1;  // pixels written: [x0, x1) x [y0, y1), inside the image
    float m[6];                   // coordinate map -> level-0 texel coordinates (Affine2)
    float inv_size[2];            // 1 / level-0 texture size
    float max_lod;                // levels - 1
    float pad1;
};
static_assert(sizeof(TextureSamplePush) == 72);
// Consecutive pixels of a row per invocation (BLOCK in texture_sample.comp).
inline constexpr std::uint32_t kTextureSampleBlock = 4;

extern const KernelDecl texture_sample;  // texture (sampled), coords, labels -> rgba (label's pixels)

// Compositing of a rendered frame (render/composite.hpp, shaders/composite.comp).
struct CompositePush {
    std::int32_t width, height, use_envmap, flags;  // flags: 1 no shading, 2 no lines
    float light[3];  // normalised (a vec3 at offset 16, std430-aligned)
    float ambient;
    float ao_strength;
    float pad[3];
};
static_assert(sizeof(CompositePush) == 48);

extern const KernelDecl composite;  // envmap (sampled), labels, table, depth, blurred, normals, ink, base -> color, shade, ao, base out

// The surface passes between the render's solves (render/normals.hpp, render/rounding.hpp), one lane
// per pixel; `flags` holds per label (shaded, textured) as a vec2.
struct SurfacePush {
    std::int32_t width, height, mode, pad;
};
static_assert(sizeof(SurfacePush) == 16);

extern const KernelDecl normals_complete;  // labels, flags, nxy -> normals
extern const KernelDecl rounding_weights;  // labels, flags, scale, normals -> weights
extern const KernelDecl compose_coords;    // labels, flags, rounded, coords -> uv (mode: 1 rounded, 2 coords)

// Composition (ops/morph.hpp, shaders/morph_over.comp): source, feature lines -> canvas (read-write).
struct MorphPush {
    std::int32_t width, height, src_width, src_height;
    std::int32_t mode, pairs, supersample, pad0;
    float source_scale, a, b, p;
    float perpendicular_scale, pad1, pad2, pad3;
    float m[6];
    float pad4, pad5;
};
static_assert(sizeof(MorphPush) == 96);
extern const KernelDecl morph_over;

// Display packing (ops/pack_rgba8.hpp, shaders/pack_rgba8.comp).
struct PackPush {
    std::int32_t width, height, channels, pad;
    float scale, offset, pad1, pad2;
};
static_assert(sizeof(PackPush) == 32);

extern const KernelDecl pack_rgba8;   // planar float -> rgba8 storage image
extern const KernelDecl pack_labels;  // int32 labels -> rgba8 storage image (push: width, height, 0, 0)


// ARAP registration (track/registration.hpp, shaders/registration_*.comp). One push block for all of
// them (shaders/registration.glsl); RegistrationCell and RegistrationPin mirror its std430 structs.
struct RegistrationPush {
    std::int32_t cells, corners, radius, max_ring;
    std::int32_t field_width, field_height, width, height;  // target distance field; source (mask) size
    float outside, prior, empty_weight, distinct_gap;
    float pin_weight;
    std::int32_t x0, y0, cell;
    std::int32_t cells_x, cells_y, pad0, pad1;
};
static_assert(sizeof(RegistrationPush) == 80);
struct RegistrationCell {
    std::int32_t corners[4];                 // lattice corner ids: tl, tr, bl, br
    std::int32_t first, count, i, j;         // line pixels [first, first + count) of the uv list; grid cell
    float weight;                            // clamp(count / cell, empty_weight, 1)
    std::int32_t ring;                       // empty-cell fill pass (0: has line pixels, -1: never filled)
    std::int32_t pad0, pad1;
};
static_assert(sizeof(RegistrationCell) == 48);
struct RegistrationPin {
    float u, v, to_x, to_y;  // bilinear coordinates of `from` in its cell; `to`
    std::int32_t cell, pad0, pad1, pad2;
};
static_assert(sizeof(RegistrationPin) == 32);
// registration_match.comp's shared arrays (MAX_SIDE, MAX_PIXELS) hold the limits of the GPU path,
// kRegistrationGpuMaxRadius and kRegistrationGpuMaxCellPixels in track/registration.hpp.

extern const KernelDecl registration_match;     // field, cells, uv, pos -> disp, distinct (1 workgroup per cell)
extern const KernelDecl registration_fill;      // cells, grid, ring offsets, ring cells, disp (1 workgroup)
extern const KernelDecl registration_fit;       // cells, rest, pos, disp -> predictions (1 lane per cell)
extern const KernelDecl registration_corners;   // cells, distinct, predictions, adjacency, pins -> pos, moved
extern const KernelDecl registration_movement;  // moved -> total (1 workgroup)
extern const KernelDecl registration_deform;    // mask, grid, corner ids, pos -> deformation (1 lane per pixel)

}  // namespace celkit::gpu::kernels
