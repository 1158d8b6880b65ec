#version 450
#extension GL_GOOGLE_include_directive : require
// Conjugate-gradient vector updates on level 0, per channel with the scalars of the state buffer
// (vectors are 0 at cells that are not free, so no mask is needed):
//   mode 0: e += alpha p, r -= alpha q   (a = p, b = q, e, r)
//   mode 1: p = z + beta p               (a = z, e = p; b and r unused)
//   mode 2: p = z                        (first iteration)
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer State { LaplaceState state; };
layout(std430, set = 0, binding = 1) readonly buffer A { vec4 a[]; };
layout(std430, set = 0, binding = 2) readonly buffer Bv { vec4 bv[]; };
layout(std430, set = 0, binding = 3) buffer E { vec4 e[]; };
layout(std430, set = 0, binding = 4) buffer R { vec4 r[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    for (int q = q0; q < q1; ++q) {
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int k = c * plane + row + q;
            if (pc.mode == 0) {
                const float alpha = state.alpha[c];
                e[k] += alpha * a[k];
                r[k] -= alpha * bv[k];
            } else if (pc.mode == 1) {
                e[k] = a[k] + state.beta[c] * e[k];
            } else {
                e[k] = a[k];
            }
        }
    }
}
