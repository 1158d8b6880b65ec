#version 450
#extension GL_GOOGLE_include_directive : require
// s = b - A x on a coarse level (nine-point, laplace_stencil9.glsl) at active cells, 0 elsewhere.
#define LAPLACE_STENCIL9_QUADS
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { vec4 a9[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, set = 0, binding = 2) readonly buffer X { vec4 xv[]; };
layout(std430, set = 0, binding = 3) writeonly buffer S { vec4 sv[]; };

#include "laplace_stencil9.glsl"

vec4 load(int o, int q, int nq, int y, int dy, int dq, vec4 fallback)
{
    const int yy = y + dy, qq = q + dq;
    return yy >= 0 && yy < pc.height && qq >= 0 && qq < nq ? xv[o + dy * nq + q + dq] : fallback;
}

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    for (int q = q0; q < q1; ++q) {
        const Stencil9 k = stencil9(q, y, nq, plane);
        const vec4 live = vec4(greaterThan(k.c, vec4(0.0)));
        [[unroll]] for (int ch = 0; ch < 4; ++ch) {
            if (ch >= pc.channels) break;
            const int o = ch * plane + row;
            const vec4 cur = xv[o + q];
            const vec4 sum = neighbour_sum9(k, load(o, q, nq, y, -1, -1, cur), load(o, q, nq, y, -1, 0, cur),
                                            load(o, q, nq, y, -1, 1, cur), load(o, q, nq, y, 0, -1, cur), cur,
                                            load(o, q, nq, y, 0, 1, cur), load(o, q, nq, y, 1, -1, cur),
                                            load(o, q, nq, y, 1, 0, cur), load(o, q, nq, y, 1, 1, cur));
            sv[o + q] = live * (b[o + q] - k.c * cur - sum);
        }
    }
}
