#version 450
#extension GL_GOOGLE_include_directive : require
// The fine residual (laplace_residual.comp, mode 0) restricted to the next coarser level, P^T r: each
// coarse cell sums the residuals of the fine cells whose parent it is (laplace_attach.comp): the
// cells of its block and orphans of the ring around it. pc.width/height: fine grid. One invocation per
// padded coarse cell (padding: 0).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer R { float r[]; };
layout(std430, set = 0, binding = 1) readonly buffer Parent { int parent[]; };
layout(std430, set = 0, binding = 2) writeonly buffer CoarseB { float bc[]; };

float acc[4] = float[4](0.0, 0.0, 0.0, 0.0);

void gather(int x, int y, int ci, int s)
{
    if (x < 0 || y < 0 || x >= pc.width || y >= pc.height) return;
    const int i = cell_index(x, y, pc.width);
    if (parent[i] != ci) return;
    [[unroll]] for (int c = 0; c < 4; ++c)
        if (c < pc.channels) acc[c] += r[c * s + i];
}

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= 4 * quads_per_row(pc.coarse_width) || cy >= pc.coarse_height) return;
    const int s = plane_cells(pc.width, pc.height), cs = plane_cells(pc.coarse_width, pc.coarse_height);
    const int ci = cell_index(cx, cy, pc.coarse_width);
    if (cx < pc.coarse_width) {
        const int x0 = 2 * cx, y0 = 2 * cy;
        for (int k = 0; k < 4; ++k) gather(x0 + (k & 1), y0 + (k >> 1), ci, s);
        for (int k = 0; k < 2; ++k) {
            gather(x0 - 1, y0 + k, ci, s);
            gather(x0 + 2, y0 + k, ci, s);
            gather(x0 + k, y0 - 1, ci, s);
            gather(x0 + k, y0 + 2, ci, s);
        }
    }
    [[unroll]] for (int c = 0; c < 4; ++c)
        if (c < pc.channels) bc[c * cs + ci] = acc[c];
}
