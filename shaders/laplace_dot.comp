#version 450
#extension GL_GOOGLE_include_directive : require
// Partial sums of r . r (slot 0) and r . z (slot 1) over free cells of level 0.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 1) readonly buffer R { float r[]; };
layout(std430, set = 0, binding = 2) readonly buffer Z { float z[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Partials { vec4 partials[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), x0 = block_first(), dx = block_stride();
    const int n = pc.width * pc.height;
    vec4 rr = vec4(0.0), rz = vec4(0.0);
    const int x1 = y < pc.height ? min(x0 + BLOCK * dx, pc.width) : 0;
    for (int x = x0; x < x1; x += dx) {
        const int i = y * pc.width + x;
        if (sink[i] < 0.0) continue;
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const float ri = r[c * n + i];
            rr[c] += ri * ri;
            rz[c] += ri * z[c * n + i];
        }
    }
    WRITE_GROUP_SUMS(partials, rr, rz)
}
