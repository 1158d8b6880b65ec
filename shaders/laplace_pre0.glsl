// The level-0 half of a V-cycle's way down, in one dispatch (laplace_pipe0.glsl): with mode bit 1 first
// the conjugate-gradient update r -= alpha A p (r_in -> r_out; A p from the direction p, so the step
// kernel need not store q = A p: 2 field passes less per cycle), then three red-black half-sweeps on
// A z = r from z = 0 (red, black, red: the first needs no neighbours), the residual s = r - A z and its
// restriction b_coarse = P^T s, with the prolongation weights computed from the words as
// laplace_pweights0.comp does (not read: 2 words per cell less). Writes z, r_out (with the update) and
// the coarse right-hand side of the owned rows. Window: rows t - 4 .. t (slots 0 .. 4), p one row
// ahead (row t + 1).
#include "laplace_common.glsl"
#include "laplace_state.glsl"


layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer State { LaplaceState state; };
layout(std430, set = 0, binding = 2) readonly buffer RIn { vec4 r_in[]; };
layout(std430, set = 0, binding = 3) readonly buffer P { vec4 pv[]; };
layout(std430, set = 0, binding = 4) writeonly buffer ROut { vec4 r_out[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Z { vec4 zv[]; };
layout(std430, set = 0, binding = 6) writeonly buffer BC { float bc[]; };

#include "laplace_pipe0.glsl"

const int SLOTS = 5;
Row0 rs[SLOTS];            // each row's stencil
vec4 rv[SLOTS][CHANNELS];  // r
vec4 zs[SLOTS][CHANNELS];  // z
vec4 pa[SLOTS], pb[SLOTS];  // each row's edge prolongation weights (edge_weights0)
vec4 ps[3][CHANNELS];      // with the update: p of rows t - 1, t, t + 1
#define LAPLACE_RESTRICTION
#include "laplace_transfer.glsl"

void main()
{
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const Lane l = lane_of(nq, pc.param);
    const bool fold = (pc.mode & 2) != 0;
    // Rows ystart .. yend - 1 are smoothed; the row above them only lends its words (the diagonal).
    const int ystart = max(l.y0 - 4, 0), yend = min(l.y1 + 3, pc.height);
    [[unroll]] for (int i = 0; i < SLOTS; ++i) {
        rs[i] = empty_row0();
        pa[i] = pb[i] = vec4(0.0);
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) rv[i][c] = zs[i][c] = vec4(0.0);
    }
    const int t0 = max(ystart - 1, 0);
    const bool first_lane = gl_SubgroupInvocationID == 0u, last_lane = gl_SubgroupInvocationID + 1u == gl_SubgroupSize;
    [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
        ps[0][c] = ps[1][c] = vec4(0.0);
        ps[2][c] = fold && l.valid && c < pc.channels ? pv[c * plane + t0 * nq + l.q] : vec4(0.0);
    }
    restriction_begin();
    int last_rr = -1;
    const int t_last = l.in_domain ? l.y1 + 2 : t0 - 1;  // an inactive segment writes nothing
    for (int t = t0; t <= t_last; ++t) {
        [[unroll]] for (int i = 0; i + 1 < SLOTS; ++i) {
            rs[i] = rs[i + 1];
            pa[i] = pa[i + 1], pb[i] = pb[i + 1];
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) rv[i][c] = rv[i + 1][c], zs[i][c] = zs[i + 1][c];
        }
        // Row t: load, update r, red from z = 0 (exact everywhere: it needs no neighbour values).
        const bool loaded = t < yend, words_only = t < ystart;
        const int o = t * nq + l.q;
        const uvec4 word = loaded && l.valid ? coef[o] : uvec4(0u);
        rs[4] = row0(word, rs[3].wd, left_word_of(word, t * nq, l, loaded));
        if (fold) {
            // p of row t + 1 (any row of the level: A p is exact on every loaded row), and the cells
            // beside the subgroup's edge quads, which no lane holds: the halo lanes' q is exact too,
            // so the sweeps' reach into the halo is what it was without the update.
            const bool ahead = loaded && t + 1 < pc.height && l.valid;
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                ps[0][c] = ps[1][c], ps[1][c] = ps[2][c];
                ps[2][c] = ahead ? pv[c * plane + o + nq] : vec4(0.0);
            }
        }
        if (words_only) {
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) rv[4][c] = zs[4][c] = vec4(0.0);
        } else {
            const vec4 red = colour_mask(t, 0) * rs[4].inv_d;
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                vec4 r = loaded && l.valid ? r_in[c * plane + o] : vec4(0.0);
                if (fold) {
                    const vec4 p = ps[1][c];
                    const float shuffled_left = subgroupShuffleUp(p.w, 1), shuffled_right = subgroupShuffleDown(p.x, 1);
                    float left = shuffled_left, right = shuffled_right;
                    if (first_lane) left = loaded && l.q > 0 && l.q <= nq ? pv[c * plane + o - 1].w : 0.0;
                    if (last_lane) right = loaded && l.q + 1 < nq ? pv[c * plane + o + 1].x : 0.0;
                    const Row0 s = rs[4];
                    const vec4 q = s.on * (s.d * p - (s.wl * vec4(left, p.xyz) + s.wr * vec4(p.yzw, right) +
                                                      s.wu * ps[0][c] + s.wd * ps[2][c]));
                    if (loaded && l.valid) r -= state.alpha[c] * q;
                }
                rv[4][c] = r;
                zs[4][c] = red * r;
                if (fold && loaded && l.core && t >= l.y0 && t < l.y1) r_out[c * plane + o] = r;
            }
        }
        // Row t - 1's edge prolongation weights (it has both neighbours now).
        edge_weights0(rs[3], rs[2], rs[4], t - 1, pa[3], pb[3]);
        // Row t - 1: black; row t - 2: red.
        [[unroll]] for (int k = 1; k <= 2; ++k) {
            const int sl = 4 - k, y = t - k;
            if (y < ystart || y >= yend) continue;
            const vec4 m = rs[sl].on * colour_mask(y, k == 1 ? 1 : 0);
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                const vec4 cur = zs[sl][c];
                const vec4 v = (rv[sl][c] + neighbours0(rs[sl], cur, zs[sl - 1][c], zs[sl + 1][c])) * rs[sl].inv_d;
                zs[sl][c] = mix(cur, v, m);
            }
        }
        // Row t - 2 is final.
        const int yz = t - 2;
        if (l.core && yz >= l.y0 && yz < l.y1)
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                zv[c * plane + yz * nq + l.q] = zs[2][c];
            }
        // Row t - 3: residual and restriction.
        const int rr = t - 3;
        if (rr >= max(l.y0 - 1, 0) && rr < l.y1) {
            const Row0 s = rs[1];
            vec4 w[4];
            cell_weights0(rs[1], rs[0], rs[2], rr, pa[1], pb[1], pa[0], pb[0], pa[2], pb[2], w);
            const vec4 w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3];
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                const vec4 z = zs[1][c];
                const vec4 res = s.on * (rv[1][c] - (s.d * z - neighbours0(s, z, zs[0][c], zs[2][c])));
                restrict_quad(c, res, w0, w1, w2, w3);
            }
            if ((rr & 1) != 0) {  // coarse row rr >> 1 has all its fine rows
                emit_coarse_row(rr >> 1, l);
            }
            last_rr = rr;
        }
    }
    if (last_rr >= 0 && (last_rr & 1) == 0) emit_coarse_row(last_rr >> 1, l);  // the bottom row was even
}
