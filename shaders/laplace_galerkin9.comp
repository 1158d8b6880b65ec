#version 450
#extension GL_GOOGLE_include_directive : require
// The next coarser nine-point operator P^T A P from a coarse level's: for each fine cell i whose
// prolongation reaches the coarse cell (I, J) (the 3 x 3 cells around (2I, 2J)) and each stencil
// neighbour j of i, P(i, IJ) a_ij P(j, K) is added to the entry of (I, J) towards K, kept when
// K - (I, J) is one of the stored directions (C, E, S, SE, SW; the others are the neighbours' by
// symmetry). One invocation per coarse quad (cells 4Q .. 4Q + 3 of row J), as laplace_galerkin0.comp:
// the five planes of fine cells 8Q - 4 .. 8Q + 11 of rows 2J - 2 .. 2J + 1 load as vec4 quads and the
// weights of cells 8Q - 2 .. 8Q + 9 of rows 2J - 2 .. 2J + 2 as pairs (102 accesses for four cells
// instead of 444); every term's window position and coarse slot is a constant.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { vec4 a9[]; };    // five planes of fine quads
layout(std430, set = 0, binding = 1) readonly buffer P { uvec4 pw[]; };   // two cells' weights per uvec4
layout(std430, set = 0, binding = 2) writeonly buffer AC { vec4 ac[]; };  // five planes of coarse quads

#include "laplace_stencil9.glsl"
#include "laplace_galerkin.glsl"

float entries[5][4][16];  // plane k of fine cell (8Q - 4 + u, 2J - 2 + v), [k][v][u]
bool row_in[5], col_in[16];  // rows 2J - 2 .. 2J + 2 and the window's columns on the fine grid (j reaches 2J + 2)

// Entry of the fine cell at window (u, v) towards (u + dx, v + dy) in the stored symmetric form; 0
// unless both are on the grid.
float fine_entry(int u, int v, int dx, int dy)
{
    if (!(row_in[v] && col_in[u] && row_in[v + dy] && col_in[u + dx])) return 0.0;
    if (dy == 0) return dx == 0 ? entries[A_C][v][u] : dx == 1 ? entries[A_E][v][u] : entries[A_E][v][u - 1];
    if (dy == 1) return dx == 0 ? entries[A_S][v][u] : dx == 1 ? entries[A_SE][v][u] : entries[A_SW][v][u];
    // dy == -1: N = S of the row above, NW = SE of (x - 1, y - 1), NE = SW of (x + 1, y - 1)
    return dx == 0 ? entries[A_S][v - 1][u] : dx == -1 ? entries[A_SE][v - 1][u - 1] : entries[A_SW][v - 1][u + 1];
}

void main()
{
    const int cq = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cq >= quads_per_row(pc.cwidth) || cy >= pc.cheight) return;
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    [[unroll]] for (int u = 0; u < 16; ++u) {
        const int x = 8 * cq - 4 + u;
        col_in[u] = x >= 0 && x < pc.width;
    }
    [[unroll]] for (int v = 0; v < 5; ++v) {
        const int y = 2 * cy - 2 + v;
        const bool row_ok = y >= 0 && y < pc.height;
        row_in[v] = row_ok;
        if (v < 4) {
            [[unroll]] for (int m = 0; m < 4; ++m) {
                const int fq = 2 * cq - 1 + m;
                const bool ok = row_ok && fq >= 0 && fq < nq;
                [[unroll]] for (int k = 0; k < 5; ++k) {
                    // C and E of the top row are never used (only its S, SE, SW: the next row's N, NW, NE).
                    const vec4 e = ok && (v > 0 || k >= A_S) ? a9[k * plane + y * nq + fq] : vec4(0.0);
                    [[unroll]] for (int c = 0; c < 4; ++c) entries[k][v][4 * m + c] = e[c];
                }
            }
        }
    }
    load_weights(cq, cy, nq);
    const bool down_ok = cy + 1 < pc.cheight;
    [[unroll]] for (int k = 0; k < 5; ++k) acc[k] = 0.0;
    [[unroll]] for (int c = 0; c < 4; ++c) {
        const int cx = 4 * cq + c;
        const bool right_ok = cx + 1 < pc.cwidth;
        // Fine cell i = (2I - 1 + a, 2J - 1 + b), a, b in 0..2: window (2c + 3 + a, b + 1), weights (2c + 1 + a, b + 1).
        [[unroll]] for (int b = 0; b < 3; ++b)
            [[unroll]] for (int a = 0; a < 3; ++a) {
                const int u = 2 * c + 3 + a, v = b + 1, pu = 2 * c + 1 + a;
                const float p_i = weights[b + 1][pu][(a == 0 ? 1 : 0) + 2 * (b == 0 ? 1 : 0)];
                [[unroll]] for (int dy = -1; dy <= 1; ++dy)
                    [[unroll]] for (int dx = -1; dx <= 1; ++dx) {
                        add_terms(a, b, dx, dy, p_i, fine_entry(u, v, dx, dy), weights[b + 1 + dy][pu + dx], right_ok,
                                  down_ok);
                    }
            }
        finish_cell(c, cx);
    }
    store_entries(cq, cy);
}
