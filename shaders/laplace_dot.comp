#version 450
#extension GL_GOOGLE_include_directive : require
// Partial sums of r . r (slot 0) and r . z (slot 1) over free cells of level 0.
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { vec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer R { vec4 r[]; };
layout(std430, set = 0, binding = 2) readonly buffer Z { vec4 z[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Partials { vec4 partials[]; };

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    vec4 rr = vec4(0.0), rz = vec4(0.0);
    if (y < pc.height && q0 < nq) {
        const int row = y * nq, q1 = min(q0 + BLOCK, nq);
        for (int q = q0; q < q1; ++q) {
            const vec4 on = vec4(greaterThanEqual(coef[SINK * plane + row + q], vec4(0.0)));
            [[unroll]] for (int c = 0; c < 4; ++c) {
                if (c >= pc.channels) break;
                const vec4 ri = on * r[c * plane + row + q];
                rr[c] += dot(ri, ri);
                rz[c] += dot(ri, z[c * plane + row + q]);
            }
        }
    }
    WRITE_GROUP_SUMS(partials, rr, rz)
}
