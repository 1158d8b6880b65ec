#version 450
#extension GL_GOOGLE_include_directive : require
// Which segments of a level's pipe kernels (laplace_pipe0.glsl, laplace_pipe9.glsl) hold part of the
// domain. A segment is one subgroup's quads (S - 2h owned, h halo quads on each side) over one
// workgroup's rows. One whose footprint (every quad and row it loads, widened by a quad and two rows)
// holds no active cell loads only zeros: every value it would write is the 0 already there (the solver
// zeroes the levels' vectors when it builds the hierarchy), and every coarse cell it would restrict to
// gets 0, so the pipe kernels skip its walk down the rows (a loop that ends at once: llvmpipe leaves a
// loop no lane runs, where both sides of a branch cost).
// One invocation per segment. Push: width, height the level; channels the halo quads h; mode the
// subgroup size S; cwidth the segments per row; cheight the rows loaded beyond the owned ones; param
// the segment rows; fparam 0 for level 0 (`words` the packed words: free or Dirichlet bits) or 1 for a
// coarse level (`words` the nine-point operator, its diagonal plane first: non-zero where active).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Words { uvec4 words[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Active { uint segment_active[]; };

void main()
{
    const int id = int(gl_GlobalInvocationID.x);
    const int per_row = pc.cwidth, bands = (pc.height + pc.param - 1) / pc.param;
    if (id >= per_row * bands) return;
    const int sy = id / per_row, sx = id - sy * per_row;
    const int s = pc.mode, h = pc.channels, nq = quads_per_row(pc.width);
    const int first = sx * (s - 2 * h) - h;  // the quad of the segment's first lane
    const int q0 = max(first - 2, 0), q1 = min(first + s + 1, nq - 1);
    const int y0 = max(sy * pc.param - pc.cheight - 2, 0), y1 = min((sy + 1) * pc.param + pc.cheight + 1, pc.height - 1);
    const uvec4 mask = pc.fparam == 0.0 ? uvec4(FREE_BIT | DIRICHLET_BIT) : uvec4(0xffffffffu);
    uvec4 cells = uvec4(0u);
    for (int y = y0; y <= y1 && all(equal(cells, uvec4(0u))); ++y)
        for (int q = q0; q <= q1; ++q) cells |= words[y * nq + q] & mask;
    segment_active[id] = any(notEqual(cells, uvec4(0u))) ? 1u : 0u;
}
