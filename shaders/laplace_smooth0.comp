#version 450
#extension GL_GOOGLE_include_directive : require
// Red-black Gauss-Seidel on level 0 for A x = b (x a correction: 0 at cells that are not free), a quad
// at a time; colour pc.param: 0 red ((x + y) even), 1 black.
//   SmoothMode_first:     that colour from x = 0 (x = b / d there, 0 elsewhere): writes every cell.
//   SmoothMode_sweep:     that colour in place. Only its components are stored (4-byte stores), so the
//                         other colour, which neighbouring invocations read, is never rewritten.
//   SmoothMode_sweep_dot: a sweep, then per workgroup the partial sums of b.b (slot 0) and b.x (slot 1):
//                         the last half-sweep of the V-cycle gives r.r and r.z of the conjugate gradients.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, set = 0, binding = 2) buffer X { vec4 xv[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Partials { vec4 partials[]; };

#include "laplace_stencil0.glsl"

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    vec4 rr = vec4(0.0), rz = vec4(0.0);
    if (y < pc.height && q0 < nq) {
        const int row = y * nq, q1 = min(q0 + BLOCK, nq);
        const bool even = ((y + pc.param) & 1) == 0;  // this colour is components 0, 2 (else 1, 3)
        const vec4 mine = even ? vec4(1.0, 0.0, 1.0, 0.0) : vec4(0.0, 1.0, 0.0, 1.0);
        uvec4 left = q0 > 0 ? coef[row + q0 - 1] : uvec4(0u);
        if (pc.mode == SmoothMode_first) {
            for (int q = q0; q < q1; ++q) {
                const uvec4 cw = coef[row + q];
                const Stencil0 s = stencil0(cw, left, q, y, nq);
                const vec4 inv = s.on * mine * vec4(greaterThan(s.d, vec4(0.0))) / max(s.d, vec4(1e-30));
                [[unroll]] for (int c = 0; c < 4; ++c)
                    if (c < pc.channels) xv[c * plane + row + q] = inv * b[c * plane + row + q];
                left = cw;
            }
        } else {
            vec4 prev[4], cur[4];
            [[unroll]] for (int c = 0; c < 4; ++c) {
                if (c >= pc.channels) break;
                const int o = c * plane + row;
                cur[c] = xv[o + q0];
                prev[c] = q0 > 0 ? xv[o + q0 - 1] : cur[c];
            }
            for (int q = q0; q < q1; ++q) {
                const uvec4 cw = coef[row + q];
                const Stencil0 s = stencil0(cw, left, q, y, nq);
                const bvec4 upd = bvec4(s.on * mine * vec4(greaterThan(s.d, vec4(0.0))));
                [[unroll]] for (int c = 0; c < 4; ++c) {
                    if (c >= pc.channels) break;
                    const int o = c * plane + row;
                    const vec4 next = q + 1 < nq ? xv[o + q + 1] : cur[c];
                    const vec4 up = y > 0 ? xv[o - nq + q] : cur[c];
                    const vec4 down = y + 1 < pc.height ? xv[o + nq + q] : cur[c];
                    const vec4 bq = b[o + q];
                    const vec4 v = mix(cur[c], (bq + neighbour_sum(s, prev[c], cur[c], next, up, down)) / max(s.d, vec4(1e-30)), upd);
                    if (even) {
                        xv[o + q].x = v.x;
                        xv[o + q].z = v.z;
                    } else {
                        xv[o + q].y = v.y;
                        xv[o + q].w = v.w;
                    }
                    if (pc.mode == SmoothMode_sweep_dot) {
                        rr[c] += dot(bq, bq);
                        rz[c] += dot(bq, v);
                    }
                    prev[c] = cur[c];  // the other colour, unchanged by this sweep
                    cur[c] = next;
                }
                left = cw;
            }
        }
    }
    if (pc.mode == SmoothMode_sweep_dot) WRITE_GROUP_SUMS(partials, rr, rz)
}
