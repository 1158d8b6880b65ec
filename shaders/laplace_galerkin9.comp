#version 450
#extension GL_GOOGLE_include_directive : require
// The next coarser nine-point operator P^T A P from a coarse level's, one coarse cell (I, J) per
// invocation: for each fine cell i whose prolongation reaches (I, J) (the 3 x 3 cells around (2I, 2J))
// and each stencil neighbour j of i, P(i, IJ) a_ij P(j, K) is added to the entry of (I, J) towards K,
// kept when K - (I, J) is one of the stored directions (C, E, S, SE, SW; the others are the
// neighbours' by symmetry). Unrolled as laplace_galerkin0.comp is: the 5 x 5 prolongation weights stay
// in registers and every term's coarse slot is a constant.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { float a[]; };
layout(std430, set = 0, binding = 1) readonly buffer P { uvec2 pw[]; };
layout(std430, set = 0, binding = 2) writeonly buffer AC { float ac[]; };

#include "laplace_stencil9.glsl"

int slot(int dx, int dy)
{
    if (dy == 0) return dx == 0 ? A_C : dx == 1 ? A_E : -1;
    if (dy == 1) return dx == 0 ? A_S : dx == 1 ? A_SE : dx == -1 ? A_SW : -1;
    return -1;
}

bool on_grid(int x, int y) { return x >= 0 && y >= 0 && x < pc.width && y < pc.height; }

// Entry of fine cell (x, y) towards (x + dx, y + dy) in the stored symmetric form; 0 unless both are on
// the grid.
float fine_entry(int x, int y, int dx, int dy)
{
    if (!on_grid(x, y) || !on_grid(x + dx, y + dy)) return 0.0;
    const int s = plane_cells(pc.width, pc.height);
    const int i = cell_index(x, y, pc.width);
    if (dy == 0) {
        if (dx == 0) return a[A_C * s + i];
        return dx == 1 ? a[A_E * s + i] : a[A_E * s + i - 1];  // E, or W = E of x - 1
    }
    const int pitch = 4 * quads_per_row(pc.width);
    if (dy == 1) return dx == 0 ? a[A_S * s + i] : dx == 1 ? a[A_SE * s + i] : a[A_SW * s + i];
    // dy == -1: N = S of the row above, NW = SE of (x - 1, y - 1), NE = SW of (x + 1, y - 1)
    return dx == 0 ? a[A_S * s + i - pitch] : dx == -1 ? a[A_SE * s + i - pitch - 1] : a[A_SW * s + i - pitch + 1];
}

vec4 weights[5][5];  // prolongation of (2I - 2 + u, 2J - 2 + v); 0 off the grid

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= 4 * quads_per_row(pc.cwidth) || cy >= pc.cheight) return;
    const int cs = plane_cells(pc.cwidth, pc.cheight);
    const int ci = cell_index(cx, cy, pc.cwidth);
    float acc[5] = float[5](0.0, 0.0, 0.0, 0.0, 0.0);
    if (cx < pc.cwidth) {
        [[unroll]] for (int v = 0; v < 5; ++v)
            [[unroll]] for (int u = 0; u < 5; ++u) {
                const int x = 2 * cx - 2 + u, y = 2 * cy - 2 + v;
                weights[v][u] = on_grid(x, y) ? unpack_pweights(pw[cell_index(x, y, pc.width)]) : vec4(0.0);
            }
        const bool right_ok = cx + 1 < pc.cwidth, down_ok = cy + 1 < pc.cheight;
        // Fine cell i = (2I - 1 + a, 2J - 1 + b), a, b in 0..2: weights index (a + 1, b + 1).
        [[unroll]] for (int b = 0; b < 3; ++b)
            [[unroll]] for (int a = 0; a < 3; ++a) {
                const int ix = 2 * cx - 1 + a, iy = 2 * cy - 1 + b;
                const float p_i = weights[b + 1][a + 1][(a == 0 ? 1 : 0) + 2 * (b == 0 ? 1 : 0)];
                [[unroll]] for (int dy = -1; dy <= 1; ++dy)
                    [[unroll]] for (int dx = -1; dx <= 1; ++dx) {
                        const float a_ij = fine_entry(ix, iy, dx, dy);
                        const vec4 p_j = weights[b + 1 + dy][a + 1 + dx];
                        // j's base cell relative to (I, J): floor((a + dx - 1) / 2).
                        const int bx = (a + dx + 1) / 2 - 1, by = (b + dy + 1) / 2 - 1;
                        [[unroll]] for (int k = 0; k < 4; ++k) {
                            const int kx = bx + (k & 1), ky = by + (k >> 1);
                            const int sl = slot(kx, ky);
                            if (sl < 0) continue;
                            const bool inside = (kx < 1 || right_ok) && (ky < 1 || down_ok);
                            acc[sl] += inside ? p_i * a_ij * p_j[k] : 0.0;
                        }
                    }
            }
    }
    const bool live = acc[A_C] > 0.0;
    [[unroll]] for (int k = 0; k < 5; ++k) ac[k * cs + ci] = live ? acc[k] : 0.0;
}
