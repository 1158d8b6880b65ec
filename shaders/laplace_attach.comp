#version 450
#extension GL_GOOGLE_include_directive : require
// The coarse cell (padded index) each fine cell takes its correction from and restricts its residual
// to: its own block's for members; for an orphan (laplace_aggregate.comp) the block of its first
// neighbour, in the order left, right, up, down, that is a member of another block and joined by an
// edge with w > 0; -1 for cells that are not free or touch no such neighbour (left to the smoother).
// One invocation per padded cell (padding: -1).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { float coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer Member { float member[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Parent { int parent[]; };

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= 4 * quads_per_row(pc.width) || y >= pc.height) return;
    const int s = plane_cells(pc.width, pc.height);
    const int i = cell_index(x, y, pc.width);
    int p = -1;
    if (x < pc.width && member[i] != 0.0) {
        p = cell_index(x >> 1, y >> 1, pc.coarse_width);
    } else if (x < pc.width) {
        const ivec2 nbs[4] = ivec2[4](ivec2(x - 1, y), ivec2(x + 1, y), ivec2(x, y - 1), ivec2(x, y + 1));
        for (int d = 0; d < 4 && p < 0; ++d) {
            const ivec2 q = nbs[d];
            if (coef[d * s + i] > 0.0 && (q.x >> 1 != x >> 1 || q.y >> 1 != y >> 1) &&
                member[cell_index(q.x, q.y, pc.width)] != 0.0)
                p = cell_index(q.x >> 1, q.y >> 1, pc.coarse_width);
        }
    }
    parent[i] = p;
}
