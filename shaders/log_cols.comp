#version 450
#extension GL_GOOGLE_include_directive : require
// Vertical pass of the separable LoG, radius <= 8 (log_cols_wide.comp takes any radius): response =
// g_y * second_rows + d_y * smooth_rows, from images with rows padded to whole vec4s. Streams down one
// column per invocation like conv_cols.comp, both inputs' STREAM_TAPS windows in registers; weights from
// the push constants (g half, d = g (alpha k^2 + beta), see log_rows.comp).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Smooth { float smooth_rows[]; };
layout(std430, set = 0, binding = 1) readonly buffer Second { float second_rows[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 3) readonly buffer Weights { float weights[]; };  // unused (inline)
layout(push_constant) uniform Push {
    int width, height, radius;
    int inline_weights;  // always 1 here: w[i] = g at offset i, w[26], w[27] = alpha, beta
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
    const int skip = STREAM_TAPS - (2 * r + 1);  // leading slots without a tap (weight 0)
    const int first = y0 - r - skip;
    float wg[STREAM_TAPS], wd[STREAM_TAPS], ws[STREAM_TAPS], wsd[STREAM_TAPS];
    for (int m = 0; m < STREAM_TAPS; ++m) {
        const int k = m - skip - r;
        wg[m] = m >= skip ? pc.w[abs(k)] : 0.0;
        wd[m] = wg[m] * (pc.w[26] * float(k * k) + pc.w[27]);
        if (m > 0) {
            const int at = column + clamp_index(first + m - 1, h) * stride;
            ws[m] = smooth_rows[at];
            wsd[m] = second_rows[at];
        }
    }
    const int rows = min(run, h - y0);
    for (int j = 0; j < rows; ++j) {
        for (int m = 0; m < STREAM_TAPS - 1; ++m) {
            ws[m] = ws[m + 1];
            wsd[m] = wsd[m + 1];
        }
        const int at = column + clamp_index(first + j + STREAM_TAPS - 1, h) * stride;
        ws[STREAM_TAPS - 1] = smooth_rows[at];
        wsd[STREAM_TAPS - 1] = second_rows[at];
        float acc = 0.0;
        for (int m = 0; m < STREAM_TAPS; ++m) acc += wg[m] * wsd[m] + wd[m] * ws[m];
        dst[out_column + (y0 + j) * pc.width] = acc;
    }
}
