#version 450
#extension GL_GOOGLE_include_directive : require
// Next coarser level by aggregation (laplace_aggregate.comp chose each block's member cells) with the
// Galerkin operator P^T A P of piecewise-constant P over the members: a coarse cell is free if its
// block has a member; its edge to a neighbouring block sums the fine edges from members to members of
// that block, its sink the members' sinks; edges between members cancel. Edges to orphans are left
// out: an orphan takes the correction of the block it touches (laplace_attach.comp), so its edges
// mostly fall inside that aggregate, and the coarse operator stays SPD, so the V-cycle stays a valid
// preconditioner. pc.omega scales the result (kCoarseScale, laplace_gpu.cpp). One invocation per
// padded coarse cell (padding: not free).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer FineCoef { float fine[]; };
layout(std430, set = 0, binding = 1) readonly buffer Member { float member[]; };
layout(std430, set = 0, binding = 2) writeonly buffer CoarseCoef { float coarse[]; };

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= 4 * quads_per_row(pc.coarse_width) || cy >= pc.coarse_height) return;
    const int s = plane_cells(pc.width, pc.height), cs = plane_cells(pc.coarse_width, pc.coarse_height);
    bool any = false;
    float sink = 0.0;
    vec4 w = vec4(0.0);
    if (cx < pc.coarse_width) {
        const int x1 = min(2 * cx + 1, pc.width - 1), y1 = min(2 * cy + 1, pc.height - 1);
        for (int y = 2 * cy; y <= y1; ++y)
            for (int x = 2 * cx; x <= x1; ++x) {
                const int i = cell_index(x, y, pc.width);
                if (member[i] == 0.0) continue;
                any = true;
                sink += fine[SINK * s + i];
                const int nb[4] = int[4](cell_index(max(x - 1, 0), y, pc.width), cell_index(min(x + 1, pc.width - 1), y, pc.width),
                                         cell_index(x, max(y - 1, 0), pc.width), cell_index(x, min(y + 1, pc.height - 1), pc.width));
                const bool leaves[4] = bool[4]((x & 1) == 0, (x & 1) == 1, (y & 1) == 0, (y & 1) == 1);
                [[unroll]] for (int d = 0; d < 4; ++d) {
                    const float wi = fine[d * s + i];
                    if (wi > 0.0 && leaves[d] && member[nb[d]] != 0.0) w[d] += wi;
                }
            }
    }
    const int ci = cell_index(cx, cy, pc.coarse_width);
    for (int d = 0; d < 4; ++d) coarse[d * cs + ci] = any ? pc.omega * w[d] : 0.0;
    coarse[SINK * cs + ci] = any ? pc.omega * sink : -1.0;
}
