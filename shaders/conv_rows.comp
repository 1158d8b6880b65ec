#version 450
#extension GL_GOOGLE_include_directive : require
// Horizontal pass of a separable convolution (Gaussian blur), clamp-to-edge borders.
// Each invocation writes 8 consecutive outputs of one row from a sliding window held in registers
// (two vec4s shifted by one tap per step): 2r+8 reads and 2r+1 weight reads for 8 outputs instead of
// 8(2r+1) of each. Memory reads, not arithmetic, dominate on lavapipe (every non-uniform load is a
// per-lane loop) and the window's reads hit the same cache lines on a GPU.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 2) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push { int width; int height; int radius; int pad; } pc;

void main()
{
    const int y = int(gl_GlobalInvocationID.y);
    const int x0 = int(gl_GlobalInvocationID.x) * ROW_BLOCK;
    if (y >= pc.height || x0 >= pc.width) return;
    const int row = (int(gl_GlobalInvocationID.z) * pc.height + y) * pc.width;
    const int first = x0 - pc.radius;
    // Window: a holds taps first+k .. first+k+3, b the next four.
    vec4 a = vec4(src[row + clamp_index(first, pc.width)], src[row + clamp_index(first + 1, pc.width)],
                  src[row + clamp_index(first + 2, pc.width)], src[row + clamp_index(first + 3, pc.width)]);
    vec4 b = vec4(src[row + clamp_index(first + 4, pc.width)], src[row + clamp_index(first + 5, pc.width)],
                  src[row + clamp_index(first + 6, pc.width)], src[row + clamp_index(first + 7, pc.width)]);
    vec4 lo = vec4(0.0), hi = vec4(0.0);
    for (int k = 0; k <= 2 * pc.radius; ++k) {
        const float w = weights[k];
        lo += w * a;
        hi += w * b;
        a = vec4(a.yzw, b.x);
        b = vec4(b.yzw, src[row + clamp_index(first + k + 8, pc.width)]);
    }
    store_block(row, x0, pc.width, lo, hi);
}
