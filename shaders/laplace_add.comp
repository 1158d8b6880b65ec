#version 450
#extension GL_GOOGLE_include_directive : require
// x += e at free cells of level 0 (the correction of one refinement step, fp32 solution).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 1) readonly buffer E { float e[]; };
layout(std430, set = 0, binding = 2) buffer X { float xv[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), x0 = block_first(), dx = block_stride();
    if (y >= pc.height) return;
    const int n = pc.width * pc.height;
    for (int x = x0; x < min(x0 + BLOCK * dx, pc.width); x += dx) {
        const int i = y * pc.width + x;
        if (sink[i] < 0.0) continue;
        [[unroll]] for (int c = 0; c < 4; ++c)
            if (c < pc.channels) xv[c * n + i] += e[c * n + i];
    }
}
