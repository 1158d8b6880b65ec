#version 450
#extension GL_GOOGLE_include_directive : require
// Chooses which cells of each 2x2 block (1x2 / 2x1 / 1x1 at odd borders) its coarse cell stands for:
// the largest group of free cells joined by edges with w > 0 inside the block (ties: the group of the
// first cell in scan order). The other free cells of the block ("orphans", on the far side of a cut
// through the block) are attached to a neighbouring block instead (laplace_attach.comp): aggregating
// across a cut would bridge two regions on every coarser level and couple their solutions (measured:
// 91 instead of 24 cycles on a 333x257 domain of cut regions). member = 1 for members, else 0.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { float coef[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Member { float member[]; };

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= pc.coarse_width || cy >= pc.coarse_height) return;
    const int s = plane_cells(pc.width, pc.height);
    const int x0 = 2 * cx, y0 = 2 * cy;
    const bool two_x = x0 + 1 < pc.width, two_y = y0 + 1 < pc.height;
    // Children 0..3: (x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1).
    int idx[4];
    bool present[4], is_free[4];
    for (int k = 0; k < 4; ++k) {
        present[k] = ((k & 1) == 0 || two_x) && ((k >> 1) == 0 || two_y);
        idx[k] = cell_index(x0 + (k & 1), y0 + (k >> 1), pc.width);
        is_free[k] = present[k] && coef[SINK * s + idx[k]] >= 0.0;
    }
    // Edges 0-1, 2-3 (horizontal), 0-2, 1-3 (vertical); weights are 0 unless both ends are free.
    const bool e01 = is_free[0] && is_free[1] && coef[RIGHT * s + idx[0]] > 0.0;
    const bool e23 = is_free[2] && is_free[3] && coef[RIGHT * s + idx[2]] > 0.0;
    const bool e02 = is_free[0] && is_free[2] && coef[DOWN * s + idx[0]] > 0.0;
    const bool e13 = is_free[1] && is_free[3] && coef[DOWN * s + idx[1]] > 0.0;
    // Four nodes: three relabelling passes (each edge maps the larger label onto the smaller) suffice.
    int root[4] = int[4](0, 1, 2, 3);
    for (int pass = 0; pass < 3; ++pass) {
        if (e01) { const int m = min(root[0], root[1]); root[0] = m; root[1] = m; }
        if (e23) { const int m = min(root[2], root[3]); root[2] = m; root[3] = m; }
        if (e02) { const int m = min(root[0], root[2]); root[0] = m; root[2] = m; }
        if (e13) { const int m = min(root[1], root[3]); root[1] = m; root[3] = m; }
    }
    int best = -1, best_size = 0;
    for (int r = 0; r < 4; ++r) {
        int size = 0;
        for (int k = 0; k < 4; ++k) size += is_free[k] && root[k] == r ? 1 : 0;
        if (size > best_size) { best = r; best_size = size; }
    }
    for (int k = 0; k < 4; ++k)
        if (present[k]) member[idx[k]] = is_free[k] && root[k] == best ? 1.0 : 0.0;
}
