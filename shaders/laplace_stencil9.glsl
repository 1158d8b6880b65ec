// The coarse levels' symmetric nine-point operators: five planes of signed matrix entries per level,
// C (the diagonal; > 0 at active cells, 0 elsewhere), E (to x + 1), S (to y + 1), SE (to (x + 1, y + 1))
// and SW (to (x - 1, y + 1)); the other four entries are the neighbours' (W = E of x - 1, N = S of the
// row above, NW = SE of (x - 1, y - 1), NE = SW of (x + 1, y - 1)). (A v)_i = C_i v_i + sum_k a_k v_k.
const int A_C = 0, A_E = 1, A_S = 2, A_SE = 3, A_SW = 4;

// Scalar access (setup kernels): entry of plane k at cell index i, s = plane_cells; 0 off the grid.
#define ENTRY(a, k, x, y) ((x) >= 0 && (y) >= 0 && (x) < pc.width && (y) < pc.height ? a[(k) * s + cell_index(x, y, pc.width)] : 0.0)

// Quad access (with LAPLACE_STENCIL9_QUADS defined): before including, declare
// `readonly buffer A { vec4 a9[]; }` (five planes of `plane` quads).
#ifdef LAPLACE_STENCIL9_QUADS
struct Stencil9 {
    vec4 c, w, e, n, s, nw, ne, sw, se;
};

Stencil9 stencil9(int q, int y, int nq, int plane)
{
    const int row = y * nq;
    Stencil9 k;
    k.c = a9[A_C * plane + row + q];
    k.e = a9[A_E * plane + row + q];
    k.s = a9[A_S * plane + row + q];
    k.se = a9[A_SE * plane + row + q];
    k.sw = a9[A_SW * plane + row + q];
    const vec4 e_prev = q > 0 ? a9[A_E * plane + row + q - 1] : vec4(0.0);
    k.w = vec4(e_prev.w, k.e.xyz);
    if (y > 0) {
        const int up = row - nq;
        k.n = a9[A_S * plane + up + q];
        const vec4 se_up = a9[A_SE * plane + up + q], sw_up = a9[A_SW * plane + up + q];
        const vec4 se_up_prev = q > 0 ? a9[A_SE * plane + up + q - 1] : vec4(0.0);
        const vec4 sw_up_next = q + 1 < nq ? a9[A_SW * plane + up + q + 1] : vec4(0.0);
        k.nw = vec4(se_up_prev.w, se_up.xyz);
        k.ne = vec4(sw_up.yzw, sw_up_next.x);
    } else {
        k.n = k.nw = k.ne = vec4(0.0);
    }
    return k;
}

// sum_k a_k v_k over the eight neighbours, v given as the quads q - 1, q, q + 1 of rows y - 1, y, y + 1.
vec4 neighbour_sum9(Stencil9 k, vec4 up_prev, vec4 up, vec4 up_next, vec4 prev, vec4 cur, vec4 next, vec4 down_prev,
                    vec4 down, vec4 down_next)
{
    return k.w * vec4(prev.w, cur.xyz) + k.e * vec4(cur.yzw, next.x) + k.n * up + k.s * down +
           k.nw * vec4(up_prev.w, up.xyz) + k.ne * vec4(up.yzw, up_next.x) + k.sw * vec4(down_prev.w, down.xyz) +
           k.se * vec4(down.yzw, down_next.x);
}
#endif
