#version 450
#extension GL_GOOGLE_include_directive : require
// Red-black Gauss-Seidel smoothing of A x = b on one level (red: (x + y) even), a quad at a time.
//   mode 0: the first red sweep from x = 0 (red = b / d, everything else 0): writes every cell.
//   mode 1: sweep of colour `parity`. Only that colour's components are stored (4-byte stores), so the
//           other colour, which neighbouring invocations read, is never rewritten.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { vec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, set = 0, binding = 2) buffer X { vec4 xv[]; };

#include "laplace_stencil.glsl"

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    if (pc.mode == 0) {
        const bvec4 red = equal((ivec4(0, 1, 2, 3) + y) & 1, ivec4(0));
        for (int q = q0; q < q1; ++q) {
            const QuadCoef k = load_coef(row + q, plane);
            const vec4 d = quad_diagonal(k);
            const bvec4 on = bvec4(uvec4(red) & uvec4(greaterThanEqual(k.sink, vec4(0.0))) & uvec4(greaterThan(d, vec4(0.0))));
            const vec4 inv = vec4(on) / max(d, vec4(1e-30));
            [[unroll]] for (int c = 0; c < 4; ++c)
                if (c < pc.channels) xv[c * plane + row + q] = inv * b[c * plane + row + q];
        }
        return;
    }
    const bool even = ((y + pc.parity) & 1) == 0;  // this colour is components 0, 2 (else 1, 3)
    vec4 prev[4], cur[4];
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int o = c * plane + row;
        cur[c] = xv[o + q0];
        prev[c] = q0 > 0 ? xv[o + q0 - 1] : cur[c];
    }
    for (int q = q0; q < q1; ++q) {
        const QuadCoef k = load_coef(row + q, plane);
        const vec4 d = quad_diagonal(k);
        const bvec4 on = bvec4(uvec4(greaterThanEqual(k.sink, vec4(0.0))) & uvec4(greaterThan(d, vec4(0.0))));
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * plane + row;
            const vec4 next = q + 1 < nq ? xv[o + q + 1] : cur[c];
            const vec4 up = y > 0 ? xv[o - nq + q] : cur[c];
            const vec4 down = y + 1 < pc.height ? xv[o + nq + q] : cur[c];
            const vec4 v = mix(cur[c], (b[o + q] + neighbour_sum(k, prev[c], cur[c], next, up, down)) / max(d, vec4(1e-30)), on);
            if (even) {
                xv[o + q].x = v.x;
                xv[o + q].z = v.z;
            } else {
                xv[o + q].y = v.y;
                xv[o + q].w = v.w;
            }
            prev[c] = cur[c];  // the other colour, unchanged by this sweep
            cur[c] = next;
        }
    }
}
