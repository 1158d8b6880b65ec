#version 450
#extension GL_GOOGLE_include_directive : require
// Vector updates on level 0, per channel with the scalars of the state buffer (vectors are 0 at cells
// that are not free, so no mask is needed):
//   VectorMode_cg_finish: e += alpha a   (a = p: the last conjugate-gradient step)
//   VectorMode_add:       e += a         (x += correction)
//   VectorMode_cg_finish_either: e += alpha (a or b): the direction the last step wrote, a = p after an
//                         even count of steps, b = p2 after an odd one (GpuSolve's ping-pong; the
//                         iteration stops before its step, so steps = 1 + max(iterations - 1, 0))
#include "laplace_common.glsl"
#include "laplace_state.glsl"

layout(std430, set = 0, binding = 0) readonly buffer State { LaplaceState state; };
layout(std430, set = 0, binding = 1) readonly buffer Av { vec4 av[]; };
layout(std430, set = 0, binding = 2) readonly buffer Bv { vec4 bv[]; };
layout(std430, set = 0, binding = 3) buffer E { vec4 e[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    const int steps = 1 + max(int(state.counters.x) - 1, 0);
    for (int q = q0; q < q1; ++q) {
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int k = c * plane + row + q;
            if (pc.mode == VectorMode_cg_finish) {
                e[k] += state.alpha[c] * av[k];
            } else if (pc.mode == VectorMode_cg_finish_either) {
                e[k] += state.alpha[c] * ((steps & 1) != 0 ? bv[k] : av[k]);
            } else {
                e[k] += av[k];
            }
        }
    }
}
