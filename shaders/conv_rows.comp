#version 450
#extension GL_GOOGLE_include_directive : require
// Horizontal pass of a separable convolution (Gaussian blur), clamp-to-edge borders, into an image whose
// rows are padded to whole vec4s (padded_vec4s): the outputs leave as vec4 stores.
// Each invocation writes ROW_BLOCK consecutive outputs of one row from a sliding window held in
// registers (vec4s shifted by one tap per step): 2r+ROW_BLOCK reads and 2r+1 weight reads for
// ROW_BLOCK outputs instead of ROW_BLOCK(2r+1) of each. Memory reads, not arithmetic, dominate on
// lavapipe (every non-uniform load is a per-lane loop); on a GPU the window's reads share cache lines.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { vec4 dst[]; };  // padded rows
layout(std430, set = 0, binding = 2) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push {
    int width, height, radius;
    int inline_weights;  // 1: weights[r + i] = w[i] (symmetric half) in push constants, 0: in the buffer
    float w[28];
} pc;

const int NV = ROW_BLOCK / 4;

void main()
{
    const int y = int(gl_GlobalInvocationID.y);
    const int x0 = int(gl_GlobalInvocationID.x) * ROW_BLOCK;
    if (y >= pc.height || x0 >= pc.width) return;
    const int row = (int(gl_GlobalInvocationID.z) * pc.height + y) * pc.width;
    const int first = x0 - pc.radius;
    // win holds taps first+k .. first+k+ROW_BLOCK-1 at step k (constant indices only: registers).
    vec4 win[NV], acc[NV];
    for (int i = 0; i < NV; ++i) {
        const int p = first + 4 * i;
        win[i] = vec4(src[row + clamp_index(p, pc.width)], src[row + clamp_index(p + 1, pc.width)],
                      src[row + clamp_index(p + 2, pc.width)], src[row + clamp_index(p + 3, pc.width)]);
        acc[i] = vec4(0.0);
    }
#define TAPS(WEIGHT)                                                                                     \
    for (int k = 0; k <= 2 * pc.radius; ++k) {                                                       \
        const float w = WEIGHT;                                                                      \
        for (int i = 0; i < NV; ++i) acc[i] += w * win[i];                                           \
        for (int i = 0; i < NV - 1; ++i) win[i] = vec4(win[i].yzw, win[i + 1].x);                    \
        win[NV - 1] = vec4(win[NV - 1].yzw, src[row + clamp_index(first + k + ROW_BLOCK, pc.width)]); \
    }
    if (pc.inline_weights != 0) {
        TAPS(pc.w[abs(k - pc.radius)])
    } else {
        TAPS(weights[k])
    }
    const int out_row = (int(gl_GlobalInvocationID.z) * pc.height + y) * padded_vec4s(pc.width) + x0 / 4;
    for (int i = 0; i < NV; ++i)
        if (x0 + 4 * i < pc.width) dst[out_row + i] = acc[i];
}
