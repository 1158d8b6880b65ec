#version 450
#extension GL_GOOGLE_include_directive : require
// Vertical pass of a separable convolution, radius <= 8 (conv_cols_wide.comp takes any radius), from an
// image with rows padded to whole vec4s, clamp-to-edge borders. Each invocation streams down one column
// over stream_run(height) rows: every source sample is read once per invocation plus a 2r halo, and the
// STREAM_TAPS window and the weights stay in registers (constant indices: the tap loop is unrolled;
// taps past 2r+1 weigh 0). On lavapipe, where each storage-buffer access is a loop over the SIMD lanes,
// this reads ~1.2 samples per output against (2r+16)/16 for the blocked pass, and ran 1.5x faster.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 2) readonly buffer Weights { float weights[]; };  // unused (inline)
layout(push_constant) uniform Push {
    int width, height, radius;
    int inline_weights;  // always 1 here: w[i] = weight at offset i (symmetric half)
    float w[28];
} pc;

void main()
{
    const int x = int(gl_GlobalInvocationID.x);
    const int run = stream_run(pc.height);
    const int y0 = int(gl_GlobalInvocationID.y) * run;
    if (x >= pc.width || y0 >= pc.height) return;
    const int h = pc.height, r = pc.radius, stride = 4 * padded_vec4s(pc.width);
    const int column = int(gl_GlobalInvocationID.z) * h * stride + x;
    const int out_column = int(gl_GlobalInvocationID.z) * h * pc.width + x;
    // Slot m holds source row y - r - skip + m while output row y is computed; slots below skip weigh 0.
    const int skip = STREAM_TAPS - (2 * r + 1);
    const int first = y0 - r - skip;
    float wt[STREAM_TAPS], win[STREAM_TAPS];
    for (int m = 0; m < STREAM_TAPS; ++m) {
        wt[m] = m >= skip ? pc.w[abs(m - skip - r)] : 0.0;
        if (m > 0) win[m] = src[column + clamp_index(first + m - 1, h) * stride];
    }
    const int rows = min(run, h - y0);
    for (int j = 0; j < rows; ++j) {
        for (int m = 0; m < STREAM_TAPS - 1; ++m) win[m] = win[m + 1];
        win[STREAM_TAPS - 1] = src[column + clamp_index(first + j + STREAM_TAPS - 1, h) * stride];
        float acc = 0.0;
        for (int m = 0; m < STREAM_TAPS; ++m) acc += wt[m] * win[m];
        dst[out_column + (y0 + j) * pc.width] = acc;
    }
}
