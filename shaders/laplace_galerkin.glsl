// What the Galerkin kernels (laplace_galerkin0.comp, laplace_galerkin9.comp) share: one invocation per
// coarse quad Q of coarse row J, the prolongation weights of fine cells 8Q - 2 .. 8Q + 9 of rows
// 2J - 2 .. 2J + 2 in registers, each term P(i, IJ) a_ij P(j, K) added to the coarse entry it
// reaches, and the quad's five entries stored as vec4s. Before including: laplace_common.glsl,
// laplace_stencil9.glsl, `readonly buffer P { uvec4 pw[]; }` (two cells' weights per uvec4) and
// `writeonly buffer AC { vec4 ac[]; }` (five planes of coarse quads).
#ifndef CELKIT_LAPLACE_GALERKIN_GLSL
#define CELKIT_LAPLACE_GALERKIN_GLSL

vec4 weights[5][12];  // prolongation of (8Q - 2 + u, 2J - 2 + v); 0 off the grid
float acc[5];         // the entries (C, E, S, SE, SW) of the coarse cell being summed
vec4 out_entries[5];  // the quad's entries, one coarse cell per component

void load_weights(int cq, int cy, int nq)
{
    [[unroll]] for (int v = 0; v < 5; ++v) {
        const int y = 2 * cy - 2 + v;
        const bool row_ok = y >= 0 && y < pc.height;
        [[unroll]] for (int m = 0; m < 6; ++m) {
            const int x = 8 * cq - 2 + 2 * m;  // the pair's first cell
            const uvec4 p = row_ok && x >= 0 && x < 4 * nq ? pw[(y * 4 * nq + x) >> 1] : uvec4(0u);
            weights[v][2 * m] = x >= 0 && x < pc.width ? unpack_pweights(p.xy) : vec4(0.0);
            weights[v][2 * m + 1] = x + 1 < pc.width ? unpack_pweights(p.zw) : vec4(0.0);
        }
    }
}

// Whether a fine cell of that parity can have a weight towards base + (k & 1, k >> 1): an even
// coordinate's cell lies on its base's line (laplace_pweights*.comp), so it never reaches past it. The
// other terms are zero and skipped when compiling.
bool weight_can_be_nonzero(bool x_odd, bool y_odd, int k) { return (x_odd || (k & 1) == 0) && (y_odd || (k >> 1) == 0); }

// The stored direction (plane) of a coarse offset; -1 for the neighbours' (by symmetry).
int slot(int dx, int dy)
{
    if (dy == 0) return dx == 0 ? A_C : dx == 1 ? A_E : -1;
    if (dy == 1) return dx == 0 ? A_S : dx == 1 ? A_SE : dx == -1 ? A_SW : -1;
    return -1;
}

// Adds P(i, IJ) a_ij P(j, K) for every stored K, with fine cell i = (2I - 1 + a, 2J - 1 + b) and
// j = i + (dx, dy); every argument but the values is a compile-time constant after unrolling.
void add_terms(int a, int b, int dx, int dy, float p_i, float a_ij, vec4 p_j, bool right_ok, bool down_ok)
{
    // j's base cell relative to (I, J): floor((a + dx - 1) / 2); j odd along x when a + dx is even.
    const int bx = (a + dx + 1) / 2 - 1, by = (b + dy + 1) / 2 - 1;
    const bool jx_odd = ((a + dx) & 1) == 0, jy_odd = ((b + dy) & 1) == 0;
    [[unroll]] for (int k = 0; k < 4; ++k) {
        const int kx = bx + (k & 1), ky = by + (k >> 1);
        const int sl = slot(kx, ky);
        if (sl < 0 || !weight_can_be_nonzero(jx_odd, jy_odd, k)) continue;
        const bool inside = (kx < 1 || right_ok) && (ky < 1 || down_ok);
        acc[sl] += inside ? p_i * a_ij * p_j[k] : 0.0;
    }
}

// Coarse cell c of the quad is summed: its entries (all 0 unless its diagonal is positive) go to
// component c, and acc starts again.
void finish_cell(int c, int cx)
{
    const bool live = cx < pc.cwidth && acc[A_C] > 0.0;
    [[unroll]] for (int k = 0; k < 5; ++k) {
        out_entries[k][c] = live ? acc[k] : 0.0;
        acc[k] = 0.0;
    }
}

void store_entries(int cq, int cy)
{
    const int cplane = plane_quads(pc.cwidth, pc.cheight), o = cy * quads_per_row(pc.cwidth) + cq;
    [[unroll]] for (int k = 0; k < 5; ++k) ac[k * cplane + o] = out_entries[k];
}

#endif
