#version 450
#extension GL_GOOGLE_include_directive : require
// Prolongation weights from level l + 1 to a coarse level l >= 1 (nine-point operator,
// laplace_stencil9.glsl), as laplace_pweights0.comp does for level 0, with couplings c_k = max(-a_k, 0).
// An edge point collapses the stencil across its interpolation line, and a diagonal coupling joins the
// coarse neighbour on its side only when that diagonal cell is itself coupled to it: otherwise it is
// cancelled like the couplings across the line. Plain black-box collapsing adds every diagonal to the
// coarse neighbour, which leaks the correction through cuts that run between them (measured on a
// square with a circular cut: 53 instead of 5 cycles). Odd-odd cells: sum_k c_k P_k / C over all eight
// neighbours (the diagonal ones are coarse cells). As laplace_pweights0.comp: one invocation per quad,
// PWeightsMode_edges over every row (0 at odd-odd cells, inactive cells and the padding), then
// PWeightsMode_centres over the odd rows (invocation row j is row 2j + 1).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { vec4 a9[]; };  // five planes of quads
layout(std430, set = 0, binding = 1) buffer P { uvec2 pw[]; };

#include "laplace_stencil9.glsl"

float coupling(float entry) { return max(-entry, 0.0); }

// Plane k's entries of row y at cells 4q - 1 .. 4q + 4 (index 0 .. 5); 0 off the grid. The kernel
// reads the spans it uses: the loads of the others are dead and compiled away.
struct Span {
    float v[6];
};

Span span(int k, int q, int y, int nq, int plane)
{
    Span s;
    const bool row_ok = y >= 0 && y < pc.height;
    const int o = k * plane + y * nq + q;
    const vec4 cur = row_ok ? a9[o] : vec4(0.0);
    s.v[0] = row_ok && q > 0 ? a9[o - 1].w : 0.0;
    [[unroll]] for (int j = 0; j < 4; ++j) s.v[1 + j] = 4 * q + j < pc.width ? cur[j] : 0.0;
    s.v[5] = row_ok && 4 * q + 4 < pc.width ? a9[o + 1].x : 0.0;
    return s;
}

void main()
{
    const int q = int(gl_GlobalInvocationID.x), nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const bool centres = pc.mode == PWeightsMode_centres;
    const int y = centres ? 2 * int(gl_GlobalInvocationID.y) + 1 : int(gl_GlobalInvocationID.y);
    if (q >= nq || y >= pc.height) return;
    const Span c0 = span(A_C, q, y, nq, plane), e0 = span(A_E, q, y, nq, plane), s0 = span(A_S, q, y, nq, plane);
    const Span se0 = span(A_SE, q, y, nq, plane), sw0 = span(A_SW, q, y, nq, plane);
    const Span s_up = span(A_S, q, y - 1, nq, plane), se_up = span(A_SE, q, y - 1, nq, plane);
    const Span sw_up = span(A_SW, q, y - 1, nq, plane), e_up = span(A_E, q, y - 1, nq, plane);
    const Span e_down = span(A_E, q, y + 1, nq, plane);
    const bool odd_y = (y & 1) != 0;
    const int i0 = cell_index(4 * q, y, pc.width), pitch = 4 * nq;
    [[unroll]] for (int j = 0; j < 4; ++j) {
        const bool odd_x = (j & 1) != 0;
        if (centres && !odd_x) continue;  // the centres pass writes the odd-odd cells only
        // Index 1 + j is the cell x, j its left neighbour, 2 + j its right one.
        const float c = c0.v[1 + j];
        const float cw = coupling(e0.v[j]), ce = coupling(e0.v[1 + j]);
        const float cn = coupling(s_up.v[1 + j]), cs = coupling(s0.v[1 + j]);
        const float cnw = coupling(se_up.v[j]), cse = coupling(se0.v[1 + j]);
        const float cne = coupling(sw_up.v[2 + j]), csw = coupling(sw0.v[1 + j]);
        vec4 w = vec4(0.0);
        if (c > 0.0) {
            if (!centres) {
                if (!odd_x && !odd_y) {
                    w = vec4(1.0, 0.0, 0.0, 0.0);
                } else if (odd_x && !odd_y) {
                    // Coarse neighbours W = (x - 1, y), E = (x + 1, y); diagonals join them through their vertical links.
                    float num_w = cw, num_e = ce, den = c - cn - cs;
                    if (s_up.v[j] != 0.0) num_w += cnw; else den -= cnw;
                    if (s0.v[j] != 0.0) num_w += csw; else den -= csw;
                    if (s_up.v[2 + j] != 0.0) num_e += cne; else den -= cne;
                    if (s0.v[2 + j] != 0.0) num_e += cse; else den -= cse;
                    if (den > 1e-6 * c) w = vec4(num_w, num_e, 0.0, 0.0) / den;
                } else if (!odd_x && odd_y) {
                    // Coarse neighbours N = (x, y - 1), S = (x, y + 1); diagonals join them through their horizontal links.
                    float num_n = cn, num_s = cs, den = c - cw - ce;
                    if (e_up.v[j] != 0.0) num_n += cnw; else den -= cnw;
                    if (e_up.v[1 + j] != 0.0) num_n += cne; else den -= cne;
                    if (e_down.v[j] != 0.0) num_s += csw; else den -= csw;
                    if (e_down.v[1 + j] != 0.0) num_s += cse; else den -= cse;
                    if (den > 1e-6 * c) w = vec4(num_n, 0.0, num_s, 0.0) / den;
                }
            } else {
                // W and N share this cell's base, E and S are one coarse cell over; the diagonals are coarse cells.
                const int i = i0 + j, x = 4 * q + j;
                const vec4 pw_w = unpack_pweights(pw[i - 1]);
                const vec4 pw_e = x + 1 < pc.width ? unpack_pweights(pw[i + 1]) : vec4(0.0);
                const vec4 pw_n = unpack_pweights(pw[i - pitch]);
                const vec4 pw_s = y + 1 < pc.height ? unpack_pweights(pw[i + pitch]) : vec4(0.0);
                w = vec4(cw * pw_w.x + cn * pw_n.x + cnw, ce * pw_e.x + cn * pw_n.y + cne, cw * pw_w.z + cs * pw_s.x + csw,
                         ce * pw_e.z + cs * pw_s.y + cse) / c;
            }
        }
        pw[i0 + j] = pack_pweights(w);
    }
}
