#version 450
#extension GL_GOOGLE_include_directive : require
// x += P x_coarse: each cell adds the correction of its parent coarse cell (laplace_attach.comp; -1:
// none). pc.width/height: this level; coarse_width/height: the next coarser one.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Parent { ivec4 parent[]; };
layout(std430, set = 0, binding = 1) readonly buffer Coarse { float xc[]; };
layout(std430, set = 0, binding = 2) buffer X { vec4 xv[]; };

float correction(int p, int o) { return p >= 0 ? xc[o + p] : 0.0; }

void main()
{
    const int y = int(gl_GlobalInvocationID.y), q0 = first_quad();
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    if (y >= pc.height || q0 >= nq) return;
    const int row = y * nq, q1 = min(q0 + BLOCK, nq);
    const int coarse_plane = plane_cells(pc.coarse_width, pc.coarse_height);
    for (int q = q0; q < q1; ++q) {
        const ivec4 p = parent[row + q];
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            const int o = c * coarse_plane;
            xv[c * plane + row + q] += vec4(correction(p.x, o), correction(p.y, o), correction(p.z, o), correction(p.w, o));
        }
    }
}
