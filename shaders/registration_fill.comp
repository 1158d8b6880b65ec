#version 450
#extension GL_GOOGLE_include_directive : require
// Cells without line pixels take the mean displacement of their matched 8-neighbours, ring by ring
// (track/registration.hpp). The rings do not change between iterations (a cell is matched when it has
// line pixels), so the host lists the cells of rings 1..max_ring once; one workgroup walks the rings
// with a barrier between them. Neighbours are summed in the CPU's order (dj, then di).
#include "registration.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Cells { Cell cells[]; };
layout(std430, set = 0, binding = 1) readonly buffer Grid { int cell_of_grid[]; };   // -1: not kept
layout(std430, set = 0, binding = 2) readonly buffer RingOffsets { int ring_offset[]; };  // ring k: [k-1], [k])
layout(std430, set = 0, binding = 3) readonly buffer RingCells { int ring_cells[]; };
layout(std430, set = 0, binding = 4) coherent buffer Disp { vec2 disp[]; };

void main()
{
    const int lane = int(gl_LocalInvocationID.x), lanes = int(gl_WorkGroupSize.x);
    for (int ring = 1; ring <= pc.max_ring; ++ring) {
        for (int t = ring_offset[ring - 1] + lane; t < ring_offset[ring]; t += lanes) {
            const int ci = ring_cells[t];
            const ivec2 g = cells[ci].info.zw;
            vec2 sum = vec2(0.0);
            int m = 0;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    const int ni = g.x + di, nj = g.y + dj;
                    if ((di == 0 && dj == 0) || ni < 0 || nj < 0 || ni >= pc.cells_x || nj >= pc.cells_y) continue;
                    const int nc = cell_of_grid[nj * pc.cells_x + ni];
                    if (nc < 0) continue;
                    const int nr = cells[nc].ring;
                    if (nr < 0 || nr >= ring) continue;
                    sum += disp[nc];
                    ++m;
                }
            disp[ci] = sum / float(m);  // m >= 1 by construction of the rings
        }
        memoryBarrierBuffer();
        barrier();
    }
}
