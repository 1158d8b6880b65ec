#version 450
#extension GL_GOOGLE_include_directive : require
// Prolongation weights from level l + 1 to a coarse level l >= 1 (nine-point operator,
// laplace_stencil9.glsl), as laplace_pweights0.comp does for level 0, with couplings c_k = max(-a_k, 0).
// An edge point collapses the stencil across its interpolation line, and a diagonal coupling joins the
// coarse neighbour on its side only when that diagonal cell is itself coupled to it: otherwise it is
// cancelled like the couplings across the line. Plain black-box collapsing adds every diagonal to the
// coarse neighbour, which leaks the correction through cuts that run between them (measured on a
// square with a circular cut: 53 instead of 5 cycles). Odd-odd cells: sum_k c_k P_k / C over all eight
// neighbours (the diagonal ones are coarse cells). One invocation per padded cell (padding: 0).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { float a[]; };
layout(std430, set = 0, binding = 1) buffer P { uvec2 pw[]; };

#include "laplace_stencil9.glsl"

float coupling(float entry) { return max(-entry, 0.0); }

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    const int pitch = 4 * quads_per_row(pc.width);
    if (x >= pitch || y >= pc.height) return;
    const int s = plane_cells(pc.width, pc.height);
    const int i = cell_index(x, y, pc.width);
    const bool odd_x = (x & 1) != 0, odd_y = (y & 1) != 0;
    if (pc.mode == PWeightsMode_centres && !(odd_x && odd_y)) return;
    vec4 w = vec4(0.0);
    const float c = x < pc.width ? a[A_C * s + i] : 0.0;
    if (c > 0.0) {
        const float cw = coupling(ENTRY(a, A_E, x - 1, y)), ce = coupling(ENTRY(a, A_E, x, y));
        const float cn = coupling(ENTRY(a, A_S, x, y - 1)), cs = coupling(ENTRY(a, A_S, x, y));
        const float cnw = coupling(ENTRY(a, A_SE, x - 1, y - 1)), cse = coupling(ENTRY(a, A_SE, x, y));
        const float cne = coupling(ENTRY(a, A_SW, x + 1, y - 1)), csw = coupling(ENTRY(a, A_SW, x, y));
        if (!odd_x && !odd_y) {
            w = vec4(1.0, 0.0, 0.0, 0.0);
        } else if (odd_x && !odd_y) {
            // Coarse neighbours W = (x - 1, y), E = (x + 1, y); diagonals join them through their vertical links.
            float num_w = cw, num_e = ce, den = c - cn - cs;
            if (ENTRY(a, A_S, x - 1, y - 1) != 0.0) num_w += cnw; else den -= cnw;
            if (ENTRY(a, A_S, x - 1, y) != 0.0) num_w += csw; else den -= csw;
            if (ENTRY(a, A_S, x + 1, y - 1) != 0.0) num_e += cne; else den -= cne;
            if (ENTRY(a, A_S, x + 1, y) != 0.0) num_e += cse; else den -= cse;
            if (den > 1e-6 * c) w = vec4(num_w, num_e, 0.0, 0.0) / den;
        } else if (!odd_x && odd_y) {
            // Coarse neighbours N = (x, y - 1), S = (x, y + 1); diagonals join them through their horizontal links.
            float num_n = cn, num_s = cs, den = c - cw - ce;
            if (ENTRY(a, A_E, x - 1, y - 1) != 0.0) num_n += cnw; else den -= cnw;
            if (ENTRY(a, A_E, x, y - 1) != 0.0) num_n += cne; else den -= cne;
            if (ENTRY(a, A_E, x - 1, y + 1) != 0.0) num_s += csw; else den -= csw;
            if (ENTRY(a, A_E, x, y + 1) != 0.0) num_s += cse; else den -= cse;
            if (den > 1e-6 * c) w = vec4(num_n, 0.0, num_s, 0.0) / den;
        } else if (pc.mode == PWeightsMode_centres) {
            // W and N share this cell's base, E and S are one coarse cell over; the diagonals are coarse cells.
            const vec4 pw_w = unpack_pweights(pw[i - 1]);
            const vec4 pw_e = x + 1 < pc.width ? unpack_pweights(pw[i + 1]) : vec4(0.0);
            const vec4 pw_n = unpack_pweights(pw[i - pitch]);
            const vec4 pw_s = y + 1 < pc.height ? unpack_pweights(pw[i + pitch]) : vec4(0.0);
            w = vec4(cw * pw_w.x + cn * pw_n.x + cnw, ce * pw_e.x + cn * pw_n.y + cne, cw * pw_w.z + cs * pw_s.x + csw,
                     ce * pw_e.z + cs * pw_s.y + cse) / c;
        }
    }
    pw[i] = pack_pweights(w);
}
