#version 450
#extension GL_GOOGLE_include_directive : require
// x += e on level 0 (the correction of one refinement step, fp32 solution; e is 0 where not free).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer E { vec4 e[]; };
layout(std430, set = 0, binding = 1) buffer X { vec4 xv[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    for (int q = q0; q < q1; ++q)
        [[unroll]] for (int c = 0; c < 4; ++c)
            if (c < pc.channels) xv[c * plane + row + q] += e[c * plane + row + q];
}
