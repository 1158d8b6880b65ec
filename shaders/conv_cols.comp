#version 450
#extension GL_GOOGLE_include_directive : require
// Vertical pass of a separable convolution, clamp-to-edge borders. Each invocation computes PER
// consecutive rows of one column with a sliding window: 2r+PER reads instead of PER*(2r+1).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 2) readonly buffer Weights { float weights[]; };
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
        const float v = src[plane + clamp_index(y0 - pc.radius + t, pc.height) * pc.width + x];
        for (int j = 0; j < PER; ++j) {
            const int k = t - j;  // same for all invocations: no divergence
            if (k >= 0 && k < taps) acc[j] += weights[k] * v;
        }
    }
    for (int j = 0; j < PER && y0 + j < pc.height; ++j) dst[plane + (y0 + j) * pc.width + x] = acc[j];
}
