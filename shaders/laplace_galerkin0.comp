#version 450
#extension GL_GOOGLE_include_directive : require
// Level 1's nine-point operator P^T A P from level 0's five-point one, one coarse cell (I, J) per
// invocation: the fine cells i whose prolongation reaches (I, J) are the 3 x 3 around (2I, 2J), their
// stencil neighbours j the 5 x 5 around it; each j's prolongation (laplace_pweights0.comp) adds
// P(i, IJ) a_ij P(j, K) to the entry towards K when K - (I, J) is a stored direction (C, E, S, SE, SW;
// the others are the neighbours' by symmetry). The words of the 6 x 6 fine cells (one more to the left
// and above, for the diagonals) and the weights of the 5 x 5 are loaded once.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uint coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer P { uvec2 pw[]; };
layout(std430, set = 0, binding = 2) writeonly buffer AC { float ac[]; };

#include "laplace_stencil9.glsl"

uint words[6][6];  // fine cells (2I - 3 + u, 2J - 3 + v), [v][u]; 0 off the grid
vec4 weights[5][5];  // prolongation of (2I - 2 + u, 2J - 2 + v)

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
        // Every loop is unrolled: the windows stay in registers (llvmpipe spills dynamically indexed
        // arrays to memory), and each term's coarse direction is a constant offset from (I, J), so its
        // slot is known when compiling. Zero weights and cut couplings add zero terms instead of
        // branching; the terms are summed in the order of the plain loops.
        const int fx0 = 2 * cx - 3, fy0 = 2 * cy - 3;
        [[unroll]] for (int v = 0; v < 6; ++v)
            [[unroll]] for (int u = 0; u < 6; ++u) {
                const int x = fx0 + u, y = fy0 + v;
                const bool inside = x >= 0 && y >= 0 && x < pc.width && y < pc.height;
                words[v][u] = inside ? coef[cell_index(x, y, pc.width)] : 0u;
                if (u > 0 && v > 0) weights[v - 1][u - 1] = inside ? unpack_pweights(pw[cell_index(x, y, pc.width)]) : vec4(0.0);
            }
        const bool right_ok = cx + 1 < pc.cwidth, down_ok = cy + 1 < pc.cheight;
        // Fine cell i = (2I - 1 + a, 2J - 1 + b), a, b in 0..2: words index (a + 2, b + 2), weights (a + 1, b + 1).
        [[unroll]] for (int b = 0; b < 3; ++b)
            [[unroll]] for (int a = 0; a < 3; ++a) {
                const vec4 wi = weights[b + 1][a + 1];
                const uint word = words[b + 2][a + 2];
                // i's weight towards (I, J): its base is (I - 1, .) for a = 0, (I, .) otherwise.
                const float p_i = is_free(word) ? wi[(a == 0 ? 1 : 0) + 2 * (b == 0 ? 1 : 0)] : 0.0;
                const vec2 own = edge_weights(word);
                const float wl = edge_weights(words[b + 2][a + 1]).x, wu = edge_weights(words[b + 1][a + 2]).y;
                // j = i and its four neighbours: (dx, dy) and the entry a_ij.
                const ivec2 offs[5] = ivec2[5](ivec2(0, 0), ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1));
                const float entry[5] = float[5](own.x + own.y + wl + wu, -wl, -own.x, -wu, -own.y);
                [[unroll]] for (int n = 0; n < 5; ++n) {
                    const int ua = a + 2 + offs[n].x, vb = b + 2 + offs[n].y;  // words index of j
                    // Only free neighbours are coupled.
                    const float a_ij = n == 0 || is_free(words[vb][ua]) ? entry[n] : 0.0;
                    const vec4 p_j = weights[vb - 1][ua - 1];
                    // j's base cell relative to (I, J): j = 2I - 1 + a + dx, so floor((a + dx - 1) / 2).
                    const int bx = (a + offs[n].x + 1) / 2 - 1, by = (b + offs[n].y + 1) / 2 - 1;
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
