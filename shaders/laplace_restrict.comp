#version 450
#extension GL_GOOGLE_include_directive : require
// b_coarse = P^T s: each coarse cell (I, J) sums the residual s of the fine cells whose prolongation
// weights reach it, the 3 x 3 fine cells around (2I, 2J), times those weights (laplace_pweights*.comp).
// One invocation per padded coarse cell (padding: 0).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer S { float s[]; };
layout(std430, set = 0, binding = 1) readonly buffer P { uvec2 pw[]; };
layout(std430, set = 0, binding = 2) writeonly buffer BC { float bc[]; };

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= 4 * quads_per_row(pc.cwidth) || cy >= pc.cheight) return;
    const int fs = plane_cells(pc.width, pc.height), cs = plane_cells(pc.cwidth, pc.cheight);
    const int ci = cell_index(cx, cy, pc.cwidth);
    float acc[4] = float[4](0.0, 0.0, 0.0, 0.0);
    if (cx < pc.cwidth) {
        for (int dy = -1; dy <= 1; ++dy) {
            const int fy = 2 * cy + dy;
            if (fy < 0 || fy >= pc.height) continue;
            for (int dx = -1; dx <= 1; ++dx) {
                const int fx = 2 * cx + dx;
                if (fx < 0 || fx >= pc.width) continue;
                const int fi = cell_index(fx, fy, pc.width);
                const int corner = (cx - (fx >> 1)) + 2 * (cy - (fy >> 1));  // 0..3 by construction
                const float w = unpack_pweights(pw[fi])[corner];
                if (w == 0.0) continue;
                [[unroll]] for (int c = 0; c < 4; ++c)
                    if (c < pc.channels) acc[c] += w * s[c * fs + fi];
            }
        }
    }
    [[unroll]] for (int c = 0; c < 4; ++c)
        if (c < pc.channels) bc[c * cs + ci] = acc[c];
}
