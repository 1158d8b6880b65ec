#version 450
#extension GL_GOOGLE_include_directive : require
// Level 1's nine-point operator P^T A P from level 0's five-point one. For a coarse cell (I, J), the
// fine cells i whose prolongation reaches it are the 3 x 3 around (2I, 2J), their stencil neighbours j
// the 5 x 5 around it; each j's prolongation (laplace_pweights0.comp) adds P(i, IJ) a_ij P(j, K) to
// the entry towards K when K - (I, J) is a stored direction (C, E, S, SE, SW; the others are the
// neighbours' by symmetry). One invocation per coarse quad (cells 4Q .. 4Q + 3 of row J): the words of
// fine cells 8Q - 4 .. 8Q + 11 of rows 2J - 3 .. 2J + 2 load as 4 uvec4 per row, the weights of cells
// 8Q - 2 .. 8Q + 9 of rows 2J - 2 .. 2J + 2 as 6 pairs per row, and the five entries store as vec4s:
// 58 accesses for four cells instead of 264 (llvmpipe pays per access).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer P { uvec4 pw[]; };  // two cells' weights per uvec4
layout(std430, set = 0, binding = 2) writeonly buffer AC { vec4 ac[]; };  // five planes of coarse quads

#include "laplace_stencil9.glsl"

#include "laplace_galerkin.glsl"

uint words[6][16];  // fine cells (8Q - 4 + u, 2J - 3 + v), [v][u]; 0 off the grid (padding included)

void main()
{
    const int cq = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cq >= quads_per_row(pc.cwidth) || cy >= pc.cheight) return;
    const int nq = quads_per_row(pc.width);
    // Every loop is unrolled: the windows stay in registers (llvmpipe spills dynamically indexed
    // arrays to memory), and each term's coarse direction is a constant offset from (I, J), so its
    // slot is known when compiling. Zero weights and cut couplings add zero terms instead of
    // branching; the terms are summed in the order of the plain loops.
    [[unroll]] for (int v = 0; v < 6; ++v) {
        const int y = 2 * cy - 3 + v;
        const bool row_ok = y >= 0 && y < pc.height;
        [[unroll]] for (int m = 0; m < 4; ++m) {
            const int fq = 2 * cq - 1 + m;
            const uvec4 w4 = row_ok && fq >= 0 && fq < nq ? coef[y * nq + fq] : uvec4(0u);
            [[unroll]] for (int k = 0; k < 4; ++k) words[v][4 * m + k] = 4 * fq + k < pc.width ? w4[k] : 0u;
        }
    }
    load_weights(cq, cy, nq);
    const bool down_ok = cy + 1 < pc.cheight;
    [[unroll]] for (int k = 0; k < 5; ++k) acc[k] = 0.0;
    [[unroll]] for (int c = 0; c < 4; ++c) {
        const int cx = 4 * cq + c;
        const bool right_ok = cx + 1 < pc.cwidth;
        // Fine cell i = (2I - 1 + a, 2J - 1 + b), a, b in 0..2: words index (2c + 3 + a, b + 2), weights (2c + 1 + a, b + 1).
        [[unroll]] for (int b = 0; b < 3; ++b)
            [[unroll]] for (int a = 0; a < 3; ++a) {
                const int wu = 2 * c + 3 + a, pu = 2 * c + 1 + a;
                const vec4 wi = weights[b + 1][pu];
                const uint word = words[b + 2][wu];
                // i's weight towards (I, J): its base is (I - 1, .) for a = 0, (I, .) otherwise.
                const float p_i = is_free(word) ? wi[(a == 0 ? 1 : 0) + 2 * (b == 0 ? 1 : 0)] : 0.0;
                const vec2 own = edge_weights(word);
                const float wl = edge_weights(words[b + 2][wu - 1]).x, wup = edge_weights(words[b + 1][wu]).y;
                // j = i and its four neighbours: (dx, dy) and the entry a_ij.
                const ivec2 offs[5] = ivec2[5](ivec2(0, 0), ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1));
                const float entry[5] = float[5](own.x + own.y + wl + wup, -wl, -own.x, -wup, -own.y);
                [[unroll]] for (int n = 0; n < 5; ++n) {
                    // Only free neighbours are coupled.
                    const float a_ij = n == 0 || is_free(words[b + 2 + offs[n].y][wu + offs[n].x]) ? entry[n] : 0.0;
                    const vec4 p_j = weights[b + 1 + offs[n].y][pu + offs[n].x];
                    add_terms(a, b, offs[n].x, offs[n].y, p_i, a_ij, p_j, right_ok, down_ok);
                }
            }
        finish_cell(c, cx);
    }
    store_entries(cq, cy);
}
