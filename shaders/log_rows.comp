#version 450
#extension GL_GOOGLE_include_directive : require
// Horizontal pass of the separable Laplacian of Gaussian: from one read of each tap, the Gaussian-
// smoothed row (g) and the scaled second-derivative row (d), weights [g..., d...] (see log_filter.hpp),
// into images whose rows are padded to whole vec4s (vec4 stores).
// Same sliding-window scheme as conv_rows.comp: ROW_BLOCK consecutive outputs per invocation from a
// register window, weights from push constants when they fit (uniform loads there are cheap on
// lavapipe, buffer loads inside a loop are per-lane).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Smooth { vec4 smooth_rows[]; };  // padded rows
layout(std430, set = 0, binding = 2) writeonly buffer Second { vec4 second_rows[]; };
layout(std430, set = 0, binding = 3) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push {
    int width, height, radius;
    // 1: g[r + i] = w[i] (symmetric half) and d[r + i] = g[r + i] * (w[26] * i^2 + w[27]) (the form of
    // d in filter_kernels.hpp, coefficients fitted to the float weights on the host); 0: the buffer.
    int inline_weights;
    float w[28];
} pc;

const int NV = ROW_BLOCK / 4;

void main()
{
    const int y = int(gl_GlobalInvocationID.y);
    const int x0 = int(gl_GlobalInvocationID.x) * ROW_BLOCK;
    if (y >= pc.height || x0 >= pc.width) return;
    const int row = (int(gl_GlobalInvocationID.z) * pc.height + y) * pc.width;
    const int r = pc.radius, taps = 2 * r + 1;
    const int first = x0 - r;
    vec4 win[NV], g[NV], d[NV];
    for (int i = 0; i < NV; ++i) {
        const int p = first + 4 * i;
        win[i] = vec4(src[row + clamp_index(p, pc.width)], src[row + clamp_index(p + 1, pc.width)],
                      src[row + clamp_index(p + 2, pc.width)], src[row + clamp_index(p + 3, pc.width)]);
        g[i] = vec4(0.0);
        d[i] = vec4(0.0);
    }
#define TAPS(WG, WD)                                                                                     \
    for (int k = 0; k < taps; ++k) {                                                                     \
        const float wg = WG, wd = WD;                                                                    \
        for (int i = 0; i < NV; ++i) {                                                                   \
            g[i] += wg * win[i];                                                                         \
            d[i] += wd * win[i];                                                                         \
        }                                                                                                \
        for (int i = 0; i < NV - 1; ++i) win[i] = vec4(win[i].yzw, win[i + 1].x);                        \
        win[NV - 1] = vec4(win[NV - 1].yzw, src[row + clamp_index(first + k + ROW_BLOCK, pc.width)]);     \
    }
    if (pc.inline_weights != 0) {
        TAPS(pc.w[abs(k - r)], wg * (pc.w[26] * float((k - r) * (k - r)) + pc.w[27]))
    } else {
        TAPS(weights[k], weights[taps + k])
    }
    const int out_row = (int(gl_GlobalInvocationID.z) * pc.height + y) * padded_vec4s(pc.width) + x0 / 4;
    for (int i = 0; i < NV; ++i)
        if (x0 + 4 * i < pc.width) {
            smooth_rows[out_row + i] = g[i];
            second_rows[out_row + i] = d[i];
        }
}
