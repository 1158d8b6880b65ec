// A coarse level's part of the V-cycle's way down, in one dispatch (laplace_pipe9.glsl): two sweeps of
// four-colour Gauss-Seidel on A x = b from x = 0 (colours 0 1 2 3 0 1 2 3; the first needs no
// neighbours), the residual s = b - A x and its restriction to the next level (this level's
// prolongation weights, laplace_pweights9.comp). Writes x and the next level's b for the owned rows.
// Window: laplace_window9.glsl. Included with CHANNELS 2 or 4.
#define LAPLACE_STENCIL9_QUADS
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { vec4 a9[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, set = 0, binding = 2) writeonly buffer X { vec4 xv[]; };
layout(std430, set = 0, binding = 3) readonly buffer P { uvec4 pw[]; };  // two cells' weights per uvec4
layout(std430, set = 0, binding = 4) writeonly buffer BC { float bc[]; };

#include "laplace_stencil9.glsl"
#define LAPLACE_ACTIVE_BINDING 5
#include "laplace_pipe9.glsl"
#include "laplace_window9.glsl"
#define LAPLACE_RESTRICTION
#include "laplace_transfer.glsl"

void main()
{
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const Lane l = lane_of(nq, pc.param);
    const int ystart = max(l.y0 - HALO_ROWS, 0), yend = min(l.y1 + HALO_ROWS, pc.height);
    window_clear();
    restriction_begin();
    int last_rr = -1;
    // Row ystart - 1 lends its entries (the next row's N, NW, NE) and nothing else.
    const int t_last = l.in_domain ? l.y1 + STAGES - 1 : -1;  // an inactive segment writes nothing
    for (int t = max(ystart - 1, 0); t <= t_last; ++t) {
        window_shift();
        const bool loaded = t < yend && l.valid, entries_only = t < ystart;
        const int o = t * nq + l.q;
        rs[SLOTS - 1] = load_row9(l.q, t, loaded, nq, plane, rs[SLOTS - 2]);
        // Stage 1, colour 0 from x = 0, at row t itself.
        const bvec4 first = colour9(t, 0);
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
            if (c >= pc.channels) break;
            bv[SLOTS - 1][c] = loaded && !entries_only ? b[c * plane + o] : vec4(0.0);
            xs[SLOTS - 1][c] = mix(vec4(0.0), bv[SLOTS - 1][c] * rs[SLOTS - 1].inv_c, first);
        }
        // Stages 2 .. STAGES (colours 1 2 3 0 1 2 3) at rows t - 1 .. t - STAGES + 1.
        [[unroll]] for (int k = 2; k <= STAGES; ++k) {
            const int sl = SLOTS - k, y = t - k + 1;
            if (y < ystart || y >= yend) continue;
            const bvec4 m = bvec4(vec4(colour9(y, (k - 1) & 3)) * rs[sl].on);
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                const vec4 cur = xs[sl][c];
                const vec4 v = (bv[sl][c] - neighbours9(rs[sl], xs[sl - 1][c], cur, xs[sl + 1][c])) * rs[sl].inv_c;
                xs[sl][c] = mix(cur, v, m);
            }
        }
        // Row t - STAGES + 1 is final.
        const int yx = t - (STAGES - 1);
        if (l.core && yx >= l.y0 && yx < l.y1)
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                xv[c * plane + yx * nq + l.q] = xs[2][c];
            }
        // Row t - STAGES: residual and restriction.
        const int rr = t - STAGES;
        if (rr >= max(l.y0 - 1, 0) && rr < l.y1) {
            const Row9 s = rs[1];
            const int pi = 2 * (rr * nq + l.q);
            const uvec4 p01 = l.valid ? pw[pi] : uvec4(0u), p23 = l.valid ? pw[pi + 1] : uvec4(0u);
            const vec4 w0 = unpack_pweights(p01.xy), w1 = unpack_pweights(p01.zw);
            const vec4 w2 = unpack_pweights(p23.xy), w3 = unpack_pweights(p23.zw);
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                const vec4 x = xs[1][c];
                const vec4 res = mix(vec4(0.0), bv[1][c] - s.c * x - neighbours9(s, xs[0][c], x, xs[2][c]), bvec4(s.on));
                restrict_quad(c, res, w0, w1, w2, w3);
            }
            if ((rr & 1) != 0) {
                emit_coarse_row(rr >> 1, l);
            }
            last_rr = rr;
        }
    }
    if (last_rr >= 0 && (last_rr & 1) == 0) emit_coarse_row(last_rr >> 1, l);
}
