#version 450
#extension GL_GOOGLE_include_directive : require
// Rows pass of the 4x LoG with the bilinear 4x upsampling folded in (Polyphase4 in filter_kernels.hpp):
// for input rows row0 .. row0+rows-1 (clamped) it writes smooth_x and second_x of the upsampled row, 4W
// samples, where vec4 i holds dense samples 4i .. 4i+3 (its four phases), reading the input directly:
// the unfiltered dense grid is never stored, and each phase has ~count = R/2 + 3 taps instead of 2R+1.
// Each invocation computes UP_BLOCK consecutive vec4s from a register window of input samples (the
// sliding-window scheme of conv_rows.comp); tap m's four phase weights are one vec4 load.
#include "common.glsl"

const int UP_BLOCK = 32;  // vec4s per invocation: kLog4xRowBlock in kernels.hpp

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Smooth { vec4 smooth4[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Second { vec4 second4[]; };
layout(std430, set = 0, binding = 3) readonly buffer Taps { vec4 taps[]; };  // [m] smooth, [count + m] second
layout(push_constant) uniform Push {
    int width, height;  // input image
    int lo, count;      // taps m = lo .. lo + count - 1 (input samples i + m)
    int row0, rows;     // input rows of this pass (row0 + y, clamped to the image)
    int stride_rows;    // rows per plane of smooth4 / second4
    int pad0;
} pc;

void main()
{
    const int i0 = int(gl_GlobalInvocationID.x) * UP_BLOCK;
    const int y = int(gl_GlobalInvocationID.y);
    if (i0 >= pc.width || y >= pc.rows) return;
    const int c = int(gl_GlobalInvocationID.z);
    const int in_row = (c * pc.height + clamp_index(pc.row0 + y, pc.height)) * pc.width;
    const int out_row = (c * pc.stride_rows + y) * pc.width;
    const int first = i0 + pc.lo;
    float win[UP_BLOCK];  // input samples first + m + i at tap m
    vec4 g[UP_BLOCK], d[UP_BLOCK];
    for (int i = 0; i < UP_BLOCK; ++i) {
        win[i] = src[in_row + clamp_index(first + i, pc.width)];
        g[i] = vec4(0.0);
        d[i] = vec4(0.0);
    }
    for (int m = 0; m < pc.count; ++m) {
        const vec4 tg = taps[m], td = taps[pc.count + m];
        for (int i = 0; i < UP_BLOCK; ++i) {
            g[i] += tg * win[i];
            d[i] += td * win[i];
        }
        for (int i = 0; i < UP_BLOCK - 1; ++i) win[i] = win[i + 1];
        win[UP_BLOCK - 1] = src[in_row + clamp_index(first + m + UP_BLOCK, pc.width)];
    }
    for (int i = 0; i < UP_BLOCK; ++i)
        if (i0 + i < pc.width) {
            smooth4[out_row + i0 + i] = g[i];
            second4[out_row + i0 + i] = d[i];
        }
}
