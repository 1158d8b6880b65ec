#version 450
#extension GL_GOOGLE_include_directive : require
// Which segments of the level-0 pipe kernels (laplace_pipe0.glsl) hold part of the domain. A segment is
// one subgroup's quads (S - 2 owned, a halo lane on each side) over one workgroup's rows. One whose
// footprint, widened by a quad and 6 rows each way (the reach of the sweeps' windows and of the
// restriction), holds no free or Dirichlet cell has only outside cells around it: every value it would
// write is the 0 already there (the solver zeroes the level's vectors when it builds the hierarchy)
// and every coarse cell it would restrict to gets 0, so the pipe kernels skip its walk down the rows
// (a loop that ends at once: llvmpipe leaves a loop no lane runs, while both sides of a branch cost).
// One invocation per segment: pc.mode the subgroup size S, pc.param the segment rows, pc.cwidth the
// segments per row of workgroups.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Active { uint segment_active[]; };

void main()
{
    const int id = int(gl_GlobalInvocationID.x);
    const int per_row = pc.cwidth, bands = (pc.height + pc.param - 1) / pc.param;
    if (id >= per_row * bands) return;
    const int sy = id / per_row, sx = id - sy * per_row;
    const int s = pc.mode, nq = quads_per_row(pc.width);
    const int q0 = max(sx * (s - 2) - 2, 0), q1 = min(sx * (s - 2) + s - 1, nq - 1);
    const int y0 = max(sy * pc.param - 6, 0), y1 = min((sy + 1) * pc.param + 5, pc.height - 1);
    uint cells = 0u;
    for (int y = y0; y <= y1 && cells == 0u; ++y)
        for (int q = q0; q <= q1; ++q) {
            const uvec4 w = coef[y * nq + q];
            cells |= (w.x | w.y | w.z | w.w) & (FREE_BIT | DIRICHLET_BIT);
        }
    segment_active[id] = cells != 0u ? 1u : 0u;
}
