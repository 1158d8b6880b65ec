#version 450
#extension GL_GOOGLE_include_directive : require
// Prolongation weights from level 1 to level 0 (black-box multigrid, Dendy 1982): coarse cells sit at
// the even-even fine cells. A fine cell takes
//   even-even: the coarse cell there (injection);
//   odd-even:  its left and right coarse neighbours, weights a_L / (d - a_U - a_D), a_R / (...): the
//              stencil collapsed across the interpolation line, so a cut (w = 0) or a Dirichlet
//              neighbour (in d, not a coupling) lowers the weight instead of leaking through;
//   even-odd:  the same vertically;
//   odd-odd:   the harmonic mean of its four edge neighbours' interpolations, sum_k a_k P_k / d.
// a_k = w_k for free neighbours, 0 otherwise. PWeightsMode_edges writes the first three kinds (0 at
// odd-odd cells and cells that are not free, padding included) over every row, PWeightsMode_centres
// then the odd-odd cells over the odd rows (invocation row j is fine row 2j + 1). One invocation per
// quad of four cells: its words load as one uvec4 (llvmpipe pays per access, not per byte).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) buffer P { uvec2 pw[]; };

// A quad's couplings (left, right, up, down) to free neighbours, its diagonals d and its free cells
// (0 in the padding), one cell per component.
struct Couplings {
    vec4 l, r, u, d, diag, on;
};

Couplings couplings(int q, int y, int nq)
{
    const int o = y * nq + q;
    const uvec4 cur = coef[o];
    const uvec4 up = y > 0 ? coef[o - nq] : uvec4(0u), down = y + 1 < pc.height ? coef[o + nq] : uvec4(0u);
    const uint left = q > 0 ? coef[o - 1].w : 0u, right = q + 1 < nq ? coef[o + 1].x : 0u;
    const ivec4 x = 4 * q + ivec4(0, 1, 2, 3);
    const vec4 inside = vec4(lessThan(x, ivec4(pc.width))), right_inside = vec4(lessThan(x + 1, ivec4(pc.width)));
    const vec4 wr = right_weights(cur), wd = down_weights(cur), wu = down_weights(up);
    const vec4 wl = vec4(edge_weights(left).x, wr.xyz);
    const vec4 free_cur = free_mask(cur);
    Couplings a;
    a.diag = wl + wr + wu + wd;
    a.l = wl * vec4(is_free(left) ? 1.0 : 0.0, free_cur.xyz);
    a.r = wr * vec4(free_cur.yzw, is_free(right) ? 1.0 : 0.0) * right_inside;
    a.u = wu * free_mask(up);
    a.d = wd * free_mask(down);
    a.on = free_cur * inside;
    return a;
}

void main()
{
    const int q = int(gl_GlobalInvocationID.x), nq = quads_per_row(pc.width);
    const bool centres = pc.mode == PWeightsMode_centres;
    const int y = centres ? 2 * int(gl_GlobalInvocationID.y) + 1 : int(gl_GlobalInvocationID.y);
    if (q >= nq || y >= pc.height) return;
    const Couplings a = couplings(q, y, nq);
    const int i = cell_index(4 * q, y, pc.width), pitch = 4 * nq;
    const bool odd_y = (y & 1) != 0;
    if (!centres) {
        [[unroll]] for (int j = 0; j < 4; ++j) {
            vec4 w = vec4(0.0);
            if (a.on[j] != 0.0) {
                const bool odd_x = (j & 1) != 0;
                if (!odd_x && !odd_y) {
                    w = vec4(1.0, 0.0, 0.0, 0.0);
                } else if (odd_x && !odd_y) {
                    const float ac = a.diag[j] - a.u[j] - a.d[j];
                    if (ac > 1e-6 * a.diag[j]) w = vec4(a.l[j], a.r[j], 0.0, 0.0) / ac;
                } else if (!odd_x && odd_y) {
                    const float ac = a.diag[j] - a.l[j] - a.r[j];
                    if (ac > 1e-6 * a.diag[j]) w = vec4(a.u[j], 0.0, a.d[j], 0.0) / ac;
                }
            }
            pw[i + j] = pack_pweights(w);
        }
        return;
    }
    // Odd-odd cells j = 1, 3. Left and up share the cell's base; right and down are one coarse cell over.
    [[unroll]] for (int j = 1; j < 4; j += 2) {
        const int x = 4 * q + j;
        const vec4 pl = unpack_pweights(pw[i + j - 1]);
        const vec4 pr = x + 1 < pc.width ? unpack_pweights(pw[i + j + 1]) : vec4(0.0);
        const vec4 pu = unpack_pweights(pw[i + j - pitch]);
        const vec4 pd = y + 1 < pc.height ? unpack_pweights(pw[i + j + pitch]) : vec4(0.0);
        vec4 w = vec4(0.0);
        if (a.on[j] != 0.0 && a.diag[j] > 0.0)
            w = vec4(a.l[j] * pl.x + a.u[j] * pu.x, a.r[j] * pr.x + a.u[j] * pu.y, a.l[j] * pl.z + a.d[j] * pd.x,
                     a.r[j] * pr.z + a.d[j] * pd.y) / a.diag[j];
        pw[i + j] = pack_pweights(w);
    }
}
