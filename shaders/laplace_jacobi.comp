#version 450
#extension GL_GOOGLE_include_directive : require
// Damped Jacobi on one level, a quad at a time: x_out = x + omega (b - A x) / d, ping-pong between two
// buffers; the smoother alternative to red-black Gauss-Seidel and the plain-Jacobi baseline on level 0.
//   mode 0: first sweep from x = 0 (x_out = omega b / d, 0 where not free).
//   mode 1: sweep (cells that are not free copy x_in: level 0 keeps its Dirichlet values).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { vec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, set = 0, binding = 2) readonly buffer XIn { vec4 xv[]; };
layout(std430, set = 0, binding = 3) writeonly buffer XOut { vec4 xout[]; };

#include "laplace_stencil.glsl"

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    vec4 prev[4], cur[4];
    if (pc.mode != 0) {
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * plane + row;
            cur[c] = xv[o + q0];
            prev[c] = q0 > 0 ? xv[o + q0 - 1] : cur[c];
        }
    }
    for (int q = q0; q < q1; ++q) {
        const QuadCoef k = load_coef(row + q, plane);
        const vec4 d = quad_diagonal(k);
        const vec4 on = vec4(bvec4(uvec4(greaterThanEqual(k.sink, vec4(0.0))) & uvec4(greaterThan(d, vec4(0.0)))));
        const vec4 scale = on * pc.omega / max(d, vec4(1e-30));
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * plane + row;
            if (pc.mode == 0) {
                xout[o + q] = scale * b[o + q];
                continue;
            }
            const vec4 next = q + 1 < nq ? xv[o + q + 1] : cur[c];
            const vec4 up = y > 0 ? xv[o - nq + q] : cur[c];
            const vec4 down = y + 1 < pc.height ? xv[o + nq + q] : cur[c];
            const vec4 ax = d * cur[c] - neighbour_sum(k, prev[c], cur[c], next, up, down);
            xout[o + q] = cur[c] + scale * (b[o + q] - ax);
            prev[c] = cur[c];
            cur[c] = next;
        }
    }
}
