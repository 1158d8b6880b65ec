#version 450
#extension GL_GOOGLE_include_directive : require
// Next coarser level: the Galerkin operator P^T A P of the aggregation that laplace_aggregate.comp and
// laplace_attach.comp chose (each fine cell's parent; aggregate = the cells with the same parent: a
// block's members plus the orphans attached to it). A coarse cell is free if it has any fine cell; its
// sink sums its cells' sinks and their edges to free cells without a parent (no coarse correction, as
// for a Dirichlet pixel); an edge between two aggregates adds to the coarse edge between them, edges
// inside an aggregate cancel. Cuts (w = 0), masks and Dirichlet data so carry down. The rare edge
// between diagonally adjacent aggregates (an orphan attached across a corner) has no place in the
// 5-point coarse stencil and is left out on both sides: the operator stays SPD, so the V-cycle stays a
// valid preconditioner. pc.omega scales the result (kCoarseScale, laplace_gpu.cpp). One invocation
// per padded coarse cell (padding: not free).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer FineCoef { float fine[]; };
layout(std430, set = 0, binding = 1) readonly buffer Parent { int parent[]; };
layout(std430, set = 0, binding = 2) writeonly buffer CoarseCoef { float coarse[]; };

bool any_cell = false;
float sink = 0.0;
vec4 w = vec4(0.0);

void gather(int x, int y, int ci, int s, int coarse_pitch)
{
    if (x < 0 || y < 0 || x >= pc.width || y >= pc.height) return;
    const int i = cell_index(x, y, pc.width);
    if (parent[i] != ci) return;
    any_cell = true;
    sink += fine[SINK * s + i];
    const ivec2 nbs[4] = ivec2[4](ivec2(x - 1, y), ivec2(x + 1, y), ivec2(x, y - 1), ivec2(x, y + 1));
    [[unroll]] for (int d = 0; d < 4; ++d) {
        const float wi = fine[d * s + i];  // > 0 only towards a free cell inside the grid
        if (wi <= 0.0) continue;
        const int pj = parent[cell_index(nbs[d].x, nbs[d].y, pc.width)];
        if (pj == ci) continue;
        if (pj < 0) {
            sink += wi;
            continue;
        }
        const int dx = pj % coarse_pitch - ci % coarse_pitch, dy = pj / coarse_pitch - ci / coarse_pitch;
        if (dy == 0 && dx == -1) w.x += wi;
        else if (dy == 0 && dx == 1) w.y += wi;
        else if (dx == 0 && dy == -1) w.z += wi;
        else if (dx == 0 && dy == 1) w.w += wi;
    }
}

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= 4 * quads_per_row(pc.coarse_width) || cy >= pc.coarse_height) return;
    const int s = plane_cells(pc.width, pc.height), cs = plane_cells(pc.coarse_width, pc.coarse_height);
    const int coarse_pitch = 4 * quads_per_row(pc.coarse_width);
    const int ci = cell_index(cx, cy, pc.coarse_width);
    if (cx < pc.coarse_width) {
        const int x0 = 2 * cx, y0 = 2 * cy;
        for (int k = 0; k < 4; ++k) gather(x0 + (k & 1), y0 + (k >> 1), ci, s, coarse_pitch);
        for (int k = 0; k < 2; ++k) {  // orphans of neighbouring blocks attached here
            gather(x0 - 1, y0 + k, ci, s, coarse_pitch);
            gather(x0 + 2, y0 + k, ci, s, coarse_pitch);
            gather(x0 + k, y0 - 1, ci, s, coarse_pitch);
            gather(x0 + k, y0 + 2, ci, s, coarse_pitch);
        }
    }
    for (int d = 0; d < 4; ++d) coarse[d * cs + ci] = any_cell ? pc.omega * w[d] : 0.0;
    coarse[SINK * cs + ci] = any_cell ? pc.omega * sink : -1.0;
}
