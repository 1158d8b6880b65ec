#version 450
#extension GL_GOOGLE_include_directive : require
// Vertical pass of the separable LoG: response = g_y * second_rows + d_y * smooth_rows, PER rows per
// invocation with a sliding window (see conv_cols.comp).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Smooth { float smooth_rows[]; };
layout(std430, set = 0, binding = 1) readonly buffer Second { float second_rows[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 3) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push { int width; int height; int radius; int pad; } pc;

const int PER = 4;

void main()
{
    const int x = int(gl_GlobalInvocationID.x);
    const int y0 = int(gl_GlobalInvocationID.y) * PER;
    if (x >= pc.width || y0 >= pc.height) return;
    const int plane = int(gl_GlobalInvocationID.z) * pc.height * pc.width;
    const int taps = 2 * pc.radius + 1;
    float acc[PER];
    for (int j = 0; j < PER; ++j) acc[j] = 0.0;
    for (int t = 0; t < taps + PER - 1; ++t) {
        const int i = plane + clamp_index(y0 - pc.radius + t, pc.height) * pc.width + x;
        const float s = smooth_rows[i];
        const float d = second_rows[i];
        for (int j = 0; j < PER; ++j) {
            const int k = t - j;
            if (k >= 0 && k < taps) acc[j] += weights[k] * d + weights[taps + k] * s;
        }
    }
    for (int j = 0; j < PER && y0 + j < pc.height; ++j) dst[plane + (y0 + j) * pc.width + x] = acc[j];
}
