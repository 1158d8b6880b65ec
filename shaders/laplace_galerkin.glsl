// The Galerkin operator P^T A P of the next coarser level, one coarse cell (I, J) per invocation: for
// each fine cell i whose prolongation reaches (I, J) (the 3 x 3 cells around (2I, 2J)) and each stencil
// neighbour j of i (FINE_ENTRY, declared by the includer), P(i, IJ) a_ij P(j, K) is added to the entry
// of (I, J) towards K, kept when K - (I, J) is one of the stored directions (C, E, S, SE, SW; the
// others are the neighbours' by symmetry). Included by laplace_galerkin0.comp and laplace_galerkin9.comp.
layout(std430, set = 0, binding = 1) readonly buffer P { uvec2 pw[]; };
layout(std430, set = 0, binding = 2) writeonly buffer AC { float ac[]; };

#include "laplace_stencil9.glsl"

// Slot of a coarse direction (dx, dy) among the stored ones, -1 if none.
int slot(int dx, int dy)
{
    if (dy == 0) return dx == 0 ? A_C : dx == 1 ? A_E : -1;
    if (dy == 1) return dx == 0 ? A_S : dx == 1 ? A_SE : dx == -1 ? A_SW : -1;
    return -1;
}

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= 4 * quads_per_row(pc.cwidth) || cy >= pc.cheight) return;
    const int cs = plane_cells(pc.cwidth, pc.cheight);
    const int ci = cell_index(cx, cy, pc.cwidth);
    float acc[5] = float[5](0.0, 0.0, 0.0, 0.0, 0.0);
    if (cx < pc.cwidth) {
        for (int iy = 2 * cy - 1; iy <= 2 * cy + 1; ++iy) {
            if (iy < 0 || iy >= pc.height) continue;
            for (int ix = 2 * cx - 1; ix <= 2 * cx + 1; ++ix) {
                if (ix < 0 || ix >= pc.width) continue;
                const float p_i = unpack_pweights(pw[cell_index(ix, iy, pc.width)])[(cx - (ix >> 1)) + 2 * (cy - (iy >> 1))];
                if (p_i == 0.0) continue;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int jx = ix + dx, jy = iy + dy;
                        if (jx < 0 || jy < 0 || jx >= pc.width || jy >= pc.height) continue;
                        const float a_ij = FINE_ENTRY(ix, iy, dx, dy);
                        if (a_ij == 0.0) continue;
                        const vec4 p_j = unpack_pweights(pw[cell_index(jx, jy, pc.width)]);
                        const int bx = jx >> 1, by = jy >> 1;
                        [[unroll]] for (int k = 0; k < 4; ++k) {
                            if (p_j[k] == 0.0) continue;
                            const int kx = bx + (k & 1), ky = by + (k >> 1);
                            if (kx >= pc.cwidth || ky >= pc.cheight) continue;
                            const int sl = slot(kx - cx, ky - cy);
                            if (sl >= 0) acc[sl] += p_i * a_ij * p_j[k];
                        }
                    }
            }
        }
    }
    const bool live = acc[A_C] > 0.0;
    for (int k = 0; k < 5; ++k) ac[k * cs + ci] = live ? acc[k] : 0.0;
}
