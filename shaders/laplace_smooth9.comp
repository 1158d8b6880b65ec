#version 450
#extension GL_GOOGLE_include_directive : require
// Four-colour Gauss-Seidel on a coarse level's nine-point operator (laplace_stencil9.glsl), a quad at a
// time; colour pc.param = (x & 1) + 2 (y & 1): no two cells of one colour are neighbours, so a colour
// updates in place, exactly as a sequential sweep would.
//   SmoothMode_first: colour 0 from x = 0 (x = b / C there, 0 elsewhere), every row, every cell written.
//   SmoothMode_sweep: colour pc.param in place, over the rows of its parity only (y = 2 gid.y + parity),
//                     storing only its components.
#define LAPLACE_STENCIL9_QUADS
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { vec4 a9[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, set = 0, binding = 2) buffer X { vec4 xv[]; };

#include "laplace_stencil9.glsl"

vec4 load(int o, int q, int nq, int y, int dy, int dq, vec4 fallback)
{
    const int yy = y + dy, qq = q + dq;
    return yy >= 0 && yy < pc.height && qq >= 0 && qq < nq ? xv[o + dy * nq + q + dq] : fallback;
}

void main()
{
    const int q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const bool first = pc.mode == SmoothMode_first;
    const int y = first ? int(gl_GlobalInvocationID.y) : 2 * int(gl_GlobalInvocationID.y) + (pc.param >> 1);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    const bool odd_x = (pc.param & 1) != 0;
    const vec4 mine = odd_x ? vec4(0.0, 1.0, 0.0, 1.0) : vec4(1.0, 0.0, 1.0, 0.0);
    for (int q = q0; q < q1; ++q) {
        const vec4 c = a9[A_C * plane + row + q];
        const vec4 live = vec4(greaterThan(c, vec4(0.0)));
        if (first) {
            const vec4 inv = ((y & 1) == 0 ? mine : vec4(0.0)) * live / max(c, vec4(1e-30));
            [[unroll]] for (int ch = 0; ch < 4; ++ch)
                if (ch < pc.channels) xv[ch * plane + row + q] = inv * b[ch * plane + row + q];
            continue;
        }
        const Stencil9 k = stencil9(q, y, nq, plane);
        [[unroll]] for (int ch = 0; ch < 4; ++ch) {
            if (ch >= pc.channels) break;
            const int o = ch * plane + row;
            const vec4 cur = xv[o + q];
            const vec4 sum = neighbour_sum9(k, load(o, q, nq, y, -1, -1, cur), load(o, q, nq, y, -1, 0, cur),
                                            load(o, q, nq, y, -1, 1, cur), load(o, q, nq, y, 0, -1, cur), cur,
                                            load(o, q, nq, y, 0, 1, cur), load(o, q, nq, y, 1, -1, cur),
                                            load(o, q, nq, y, 1, 0, cur), load(o, q, nq, y, 1, 1, cur));
            const vec4 v = mix(cur, (b[o + q] - sum) / max(c, vec4(1e-30)), mine * live);
            if (odd_x) {
                xv[o + q].y = v.y;
                xv[o + q].w = v.w;
            } else {
                xv[o + q].x = v.x;
                xv[o + q].z = v.z;
            }
        }
    }
}
