#version 450
#extension GL_GOOGLE_include_directive : require
// Horizontal pass of the separable Laplacian of Gaussian: from one read of each tap, the Gaussian-
// smoothed row (g) and the scaled second-derivative row (d), weights [g..., d...] (see log_filter.hpp).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Smooth { float smooth_rows[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Second { float second_rows[]; };
layout(std430, set = 0, binding = 3) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push { int width; int height; int radius; int pad; } pc;

const int PER = 4;

void main()
{
    const int y = int(gl_GlobalInvocationID.y);
    if (y >= pc.height) return;
    const int row = (int(gl_GlobalInvocationID.z) * pc.height + y) * pc.width;
    const int lanes = int(gl_WorkGroupSize.x);
    const int taps = 2 * pc.radius + 1;
    const int first = int(gl_WorkGroupID.x) * lanes * PER + int(gl_LocalInvocationID.x);
    for (int i = 0; i < PER; ++i) {
        const int x = first + i * lanes;
        if (x >= pc.width) return;
        float g = 0.0;
        float d = 0.0;
        if (x >= pc.radius && x + pc.radius < pc.width) {
            for (int k = 0; k < taps; ++k) {
                const float v = src[row + x - pc.radius + k];
                g += weights[k] * v;
                d += weights[taps + k] * v;
            }
        } else {
            for (int k = 0; k < taps; ++k) {
                const float v = src[row + clamp_index(x - pc.radius + k, pc.width)];
                g += weights[k] * v;
                d += weights[taps + k] * v;
            }
        }
        smooth_rows[row + x] = g;
        second_rows[row + x] = d;
    }
}
