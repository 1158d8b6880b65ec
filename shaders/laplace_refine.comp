#version 450
#extension GL_GOOGLE_include_directive : require
// The fp64 solution of mixed-precision iterative refinement (e is 0 where not free):
//   VectorMode_x64_copy: x64 = x (every cell: Dirichlet values included)
//   VectorMode_x64_add:  x64 += e
//   VectorMode_x64_round: x = float(x64)
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer E { vec4 e[]; };
layout(std430, set = 0, binding = 1) buffer X { vec4 xv[]; };
layout(std430, set = 0, binding = 2) buffer X64 { dvec4 x64[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    for (int q = q0; q < q1; ++q)
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int k = c * plane + row + q;
            if (pc.mode == VectorMode_x64_copy) x64[k] = dvec4(xv[k]);
            else if (pc.mode == VectorMode_x64_add) x64[k] += dvec4(e[k]);
            else xv[k] = vec4(x64[k]);
        }
}
