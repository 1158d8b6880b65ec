#version 450
#extension GL_GOOGLE_include_directive : require
// Vertical pass of the separable LoG for any radius (log_cols.comp streams radius <= 8), from images with
// rows padded to whole vec4s: response = g_y * second_rows + d_y * smooth_rows. Same sliding-
// window scheme as conv_cols.comp (COL_BLOCK consecutive rows of one column per invocation, both
// inputs' windows in registers, weights from push constants when they fit).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Smooth { float smooth_rows[]; };
layout(std430, set = 0, binding = 1) readonly buffer Second { float second_rows[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 3) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push {
    int width, height, radius;
    // 1: g[r + i] = w[i] (symmetric half) and d[r + i] = g[r + i] * (w[26] * i^2 + w[27]) (the form of
    // d in filter_kernels.hpp, coefficients fitted to the float weights on the host); 0: the buffer.
    int inline_weights;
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
    const int r = pc.radius, taps = 2 * r + 1;
    const int first = y0 - r;
    vec4 ws[NV], wd[NV], acc[NV];  // windows of smooth_rows and second_rows
    for (int i = 0; i < NV; ++i) {
        const int p = first + 4 * i;
        const ivec4 at = column + clamp(ivec4(p, p + 1, p + 2, p + 3), 0, h - 1) * stride;
        ws[i] = vec4(smooth_rows[at.x], smooth_rows[at.y], smooth_rows[at.z], smooth_rows[at.w]);
        wd[i] = vec4(second_rows[at.x], second_rows[at.y], second_rows[at.z], second_rows[at.w]);
        acc[i] = vec4(0.0);
    }
#define TAPS(WG, WD)                                                                    \
    for (int k = 0; k < taps; ++k) {                                                    \
        const float wg = WG, wdk = WD;                                                  \
        for (int i = 0; i < NV; ++i) acc[i] += wg * wd[i] + wdk * ws[i];                \
        for (int i = 0; i < NV - 1; ++i) {                                              \
            ws[i] = vec4(ws[i].yzw, ws[i + 1].x);                                       \
            wd[i] = vec4(wd[i].yzw, wd[i + 1].x);                                       \
        }                                                                               \
        const int at = column + clamp_index(first + k + COL_BLOCK, h) * stride;         \
        ws[NV - 1] = vec4(ws[NV - 1].yzw, smooth_rows[at]);                             \
        wd[NV - 1] = vec4(wd[NV - 1].yzw, second_rows[at]);                             \
    }
    if (pc.inline_weights != 0) {
        TAPS(pc.w[abs(k - r)], wg * (pc.w[26] * float((k - r) * (k - r)) + pc.w[27]))
    } else {
        TAPS(weights[k], weights[taps + k])
    }
    for (int i = 0; i < NV; ++i)
        for (int j = 0; j < 4; ++j)
            if (y0 + 4 * i + j < h) dst[out_column + (y0 + 4 * i + j) * w] = acc[i][j];
}
