#version 450
#extension GL_GOOGLE_include_directive : require
// q = A p on level 0 with partial sums of p . q (slot 0), for the conjugate-gradient step length.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 2) readonly buffer P { float p[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Q { float q[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Partials { vec4 partials[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), x0 = block_first(), dx = block_stride();
    const int n = pc.width * pc.height;
    vec4 pq = vec4(0.0);
    const int x1 = y < pc.height ? min(x0 + BLOCK * dx, pc.width) : 0;
    for (int x = x0; x < x1; x += dx) {
        const int i = y * pc.width + x;
        const float s = sink[i];
        const vec4 w = w4[i];
        const float d = diagonal(w, max(s, 0.0));
        const ivec4 nb = neighbours(x, y, pc.width, pc.height);
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * n;
            const float pi = p[o + i];
            const float qi = s >= 0.0 ? d * pi - dot(w, vec4(p[o + nb.x], p[o + nb.y], p[o + nb.z], p[o + nb.w])) : 0.0;
            q[o + i] = qi;
            pq[c] += pi * qi;
        }
    }
    WRITE_GROUP_SUMS(partials, pq, vec4(0.0))
}
