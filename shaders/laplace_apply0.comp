#version 450
#extension GL_GOOGLE_include_directive : require
// q = A p on level 0 with the partial sums of p.q per workgroup (slot 0), for the step length.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer P { vec4 p[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Q { vec4 qv[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Partials { vec4 partials[]; };

#include "laplace_stencil0.glsl"

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    vec4 pq = vec4(0.0);
    if (y < pc.height && q0 < nq) {
        const int row = y * nq, q1 = min(q0 + BLOCK, nq);
        uvec4 left = q0 > 0 ? coef[row + q0 - 1] : uvec4(0u);
        vec4 prev[4], cur[4];
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * plane + row;
            cur[c] = p[o + q0];
            prev[c] = q0 > 0 ? p[o + q0 - 1] : cur[c];
        }
        for (int q = q0; q < q1; ++q) {
            const uvec4 cw = coef[row + q];
            const Stencil0 s = stencil0(cw, left, q, y, nq);
            [[unroll]] for (int c = 0; c < 4; ++c) {
                if (c >= pc.channels) break;
                const int o = c * plane + row;
                const vec4 next = q + 1 < nq ? p[o + q + 1] : cur[c];
                const vec4 up = y > 0 ? p[o - nq + q] : cur[c];
                const vec4 down = y + 1 < pc.height ? p[o + nq + q] : cur[c];
                const vec4 qi = s.on * (s.d * cur[c] - neighbour_sum(s, prev[c], cur[c], next, up, down));
                qv[o + q] = qi;
                pq[c] += dot(cur[c], qi);
                prev[c] = cur[c];
                cur[c] = next;
            }
            left = cw;
        }
    }
    WRITE_GROUP_SUMS(partials, pq, vec4(0.0))
}
