// r = c - A x on one level, a quad at a time, in the arithmetic ACC (vec4 or dvec4); X_QUAD is the
// storage of x (vec4 or dvec4). pc.mode 1: also partial sums of r . r per workgroup (slot 0; slot 1
// = 0) for the conjugate-gradient state. Included by laplace_residual*.comp.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { vec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer C { vec4 cvec[]; };
layout(std430, set = 0, binding = 2) readonly buffer X { X_QUAD xv[]; };
layout(std430, set = 0, binding = 3) writeonly buffer R { vec4 r[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Partials { vec4 partials[]; };

#include "laplace_stencil.glsl"

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    vec4 rr = vec4(0.0);
    if (y < pc.height && q0 < nq) {
        const int row = y * nq, q1 = min(q0 + BLOCK, nq);
        X_QUAD prev[4], cur[4];
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * plane + row;
            cur[c] = xv[o + q0];
            prev[c] = q0 > 0 ? xv[o + q0 - 1] : cur[c];
        }
        for (int q = q0; q < q1; ++q) {
            const QuadCoef k = load_coef(row + q, plane);
            const ACC wl = ACC(k.wl), wr = ACC(k.wr), wu = ACC(k.wu), wd = ACC(k.wd);
            const ACC d = wl + wr + wu + wd + ACC(max(k.sink, vec4(0.0)));
            const vec4 on = vec4(greaterThanEqual(k.sink, vec4(0.0)));
            [[unroll]] for (int c = 0; c < 4; ++c) {
                if (c >= pc.channels) break;
                const int o = c * plane + row;
                const X_QUAD next = q + 1 < nq ? xv[o + q + 1] : cur[c];
                const X_QUAD up = y > 0 ? xv[o - nq + q] : cur[c];
                const X_QUAD down = y + 1 < pc.height ? xv[o + nq + q] : cur[c];
                const ACC xc = ACC(cur[c]);
                const ACC ax = d * xc - wl * ACC(prev[c].w, xc.xyz) - wr * ACC(xc.yzw, ACC(next).x) -
                               wu * ACC(up) - wd * ACC(down);
                const vec4 ri = on * vec4(ACC(cvec[o + q]) - ax);
                r[o + q] = ri;
                rr[c] += dot(ri, ri);
                prev[c] = cur[c];
                cur[c] = next;
            }
        }
    }
    if (pc.mode == 1) WRITE_GROUP_SUMS(partials, rr, vec4(0.0))
}
