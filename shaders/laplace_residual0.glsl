// r = g - A x on level 0 at free cells (0 elsewhere), a quad at a time, in the arithmetic ACC (vec4 or
// dvec4); X_QUAD is the storage of x (vec4 or dvec4). x holds a correction (0 where not free) or the
// solution (Dirichlet values in place): the same stencil serves both (laplace_common.glsl).
// pc.param bit 0: g is given (else 0). ResidualMode_with_norm: the partial sums of r.r per workgroup
// (slot 0; slot 1 = 0). Included by laplace_residual0*.comp.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer G { vec4 gv[]; };
layout(std430, set = 0, binding = 2) readonly buffer X { X_QUAD xv[]; };
layout(std430, set = 0, binding = 3) writeonly buffer R { vec4 r[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Partials { vec4 partials[]; };

#include "laplace_stencil0.glsl"

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const bool has_g = (pc.param & 1) != 0;
    vec4 rr = vec4(0.0);
    if (y < pc.height && q0 < nq) {
        const int row = y * nq, q1 = min(q0 + BLOCK, nq);
        uvec4 left = q0 > 0 ? coef[row + q0 - 1] : uvec4(0u);
        X_QUAD prev[4], cur[4];
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * plane + row;
            cur[c] = xv[o + q0];
            prev[c] = q0 > 0 ? xv[o + q0 - 1] : cur[c];
        }
        for (int q = q0; q < q1; ++q) {
            const uvec4 cw = coef[row + q];
            const Stencil0 s = stencil0(cw, left, q, y, nq);
            const ACC wl = ACC(s.wl), wr = ACC(s.wr), wu = ACC(s.wu), wd = ACC(s.wd), d = ACC(s.d);
            [[unroll]] for (int c = 0; c < 4; ++c) {
                if (c >= pc.channels) break;
                const int o = c * plane + row;
                const X_QUAD next = q + 1 < nq ? xv[o + q + 1] : cur[c];
                const X_QUAD up = y > 0 ? xv[o - nq + q] : cur[c];
                const X_QUAD down = y + 1 < pc.height ? xv[o + nq + q] : cur[c];
                const ACC xc = ACC(cur[c]);
                const ACC ax = d * xc - wl * ACC(prev[c].w, xc.xyz) - wr * ACC(xc.yzw, ACC(next).x) - wu * ACC(up) -
                               wd * ACC(down);
                const ACC g = has_g ? ACC(gv[o + q]) : ACC(0.0);
                const vec4 ri = s.on * vec4(g - ax);
                r[o + q] = ri;
                rr[c] += dot(ri, ri);
                prev[c] = cur[c];
                cur[c] = next;
            }
            left = cw;
        }
    }
    if (pc.mode == ResidualMode_with_norm) WRITE_GROUP_SUMS(partials, rr, vec4(0.0))
}
