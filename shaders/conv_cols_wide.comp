#version 450
#extension GL_GOOGLE_include_directive : require
// Vertical pass of a separable convolution for any radius (conv_cols.comp streams radius <= 8), from an
// image with rows padded to whole vec4s (padded_vec4s), clamp-to-edge borders. Each invocation computes COL_BLOCK
// consecutive rows of one column from a sliding window in registers (vec4s shifted by one row per
// tap): 2r+COL_BLOCK reads and 2r+1 weight reads for COL_BLOCK outputs. Neighbouring invocations read
// neighbouring columns (coalesced on GPUs).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 2) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push {
    int width, height, radius;
    int inline_weights;  // 1: weights[r + i] = w[i] (symmetric half) in push constants, 0: in the buffer
    float w[28];
} pc;

const int NV = COL_BLOCK / 4;

void main()
{
    const int x = int(gl_GlobalInvocationID.x);
    const int y0 = int(gl_GlobalInvocationID.y) * COL_BLOCK;
    if (x >= pc.width || y0 >= pc.height) return;
    const int w = pc.width, h = pc.height, stride = 4 * padded_vec4s(w);
    const int column = int(gl_GlobalInvocationID.z) * h * stride + x;
    const int out_column = int(gl_GlobalInvocationID.z) * h * w + x;
    const int first = y0 - pc.radius;
    // win holds rows first+k .. first+k+COL_BLOCK-1 at step k (constant indices only: registers).
    vec4 win[NV], acc[NV];
    for (int i = 0; i < NV; ++i) {
        const int p = first + 4 * i;
        win[i] = vec4(src[column + clamp_index(p, h) * stride], src[column + clamp_index(p + 1, h) * stride],
                      src[column + clamp_index(p + 2, h) * stride], src[column + clamp_index(p + 3, h) * stride]);
        acc[i] = vec4(0.0);
    }
#define TAPS(WEIGHT)                                                                               \
    for (int k = 0; k <= 2 * pc.radius; ++k) {                                                 \
        const float wk = WEIGHT;                                                               \
        for (int i = 0; i < NV; ++i) acc[i] += wk * win[i];                                    \
        for (int i = 0; i < NV - 1; ++i) win[i] = vec4(win[i].yzw, win[i + 1].x);              \
        win[NV - 1] = vec4(win[NV - 1].yzw, src[column + clamp_index(first + k + COL_BLOCK, h) * stride]); \
    }
    if (pc.inline_weights != 0) {
        TAPS(pc.w[abs(k - pc.radius)])
    } else {
        TAPS(weights[k])
    }
    for (int i = 0; i < NV; ++i)
        for (int j = 0; j < 4; ++j)
            if (y0 + 4 * i + j < h) dst[out_column + (y0 + 4 * i + j) * w] = acc[i][j];
}
