#version 450
#extension GL_GOOGLE_include_directive : require
// One damped Jacobi sweep on level 0 for the solution itself (the baseline method): at free cells
// x_out = x_in + omega (g - A x_in) / d, elsewhere x_out = x_in (Dirichlet values, 0). pc.param bit 0:
// g given; pc.fparam = omega.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer G { vec4 gv[]; };
layout(std430, set = 0, binding = 2) readonly buffer XIn { vec4 xin[]; };
layout(std430, set = 0, binding = 3) writeonly buffer XOut { vec4 xout[]; };

#include "laplace_stencil0.glsl"

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    const bool has_g = (pc.param & 1) != 0;
    uvec4 left = q0 > 0 ? coef[row + q0 - 1] : uvec4(0u);
    vec4 prev[4], cur[4];
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int o = c * plane + row;
        cur[c] = xin[o + q0];
        prev[c] = q0 > 0 ? xin[o + q0 - 1] : cur[c];
    }
    for (int q = q0; q < q1; ++q) {
        const uvec4 cw = coef[row + q];
        const Stencil0 s = stencil0(cw, left, q, y, nq);
        const vec4 step = s.on * vec4(greaterThan(s.d, vec4(0.0))) * pc.fparam / max(s.d, vec4(1e-30));
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * plane + row;
            const vec4 next = q + 1 < nq ? xin[o + q + 1] : cur[c];
            const vec4 up = y > 0 ? xin[o - nq + q] : cur[c];
            const vec4 down = y + 1 < pc.height ? xin[o + nq + q] : cur[c];
            const vec4 g = has_g ? gv[o + q] : vec4(0.0);
            const vec4 res = g - (s.d * cur[c] - neighbour_sum(s, prev[c], cur[c], next, up, down));
            xout[o + q] = cur[c] + step * res;
            prev[c] = cur[c];
            cur[c] = next;
        }
        left = cw;
    }
}
