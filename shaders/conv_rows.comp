#version 450
#extension GL_GOOGLE_include_directive : require
// Horizontal pass of a separable convolution (Gaussian blur), clamp-to-edge borders.
// Each invocation writes PER outputs spaced by the workgroup width, so neighbouring invocations read
// and write neighbouring addresses (coalesced on GPUs, contiguous SIMD lanes on lavapipe).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, set = 0, binding = 2) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push { int width; int height; int radius; int pad; } pc;

const int PER = 4;

void main()
{
    const int y = int(gl_GlobalInvocationID.y);
    if (y >= pc.height) return;
    const int row = (int(gl_GlobalInvocationID.z) * pc.height + y) * pc.width;
    const int lanes = int(gl_WorkGroupSize.x);
    const int first = int(gl_WorkGroupID.x) * lanes * PER + int(gl_LocalInvocationID.x);
    for (int i = 0; i < PER; ++i) {
        const int x = first + i * lanes;
        if (x >= pc.width) return;
        float acc = 0.0;
        if (x >= pc.radius && x + pc.radius < pc.width) {  // interior: no clamping
            for (int k = 0; k <= 2 * pc.radius; ++k) acc += weights[k] * src[row + x - pc.radius + k];
        } else {
            for (int k = 0; k <= 2 * pc.radius; ++k)
                acc += weights[k] * src[row + clamp_index(x - pc.radius + k, pc.width)];
        }
        dst[row + x] = acc;
    }
}
