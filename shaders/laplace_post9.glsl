// A coarse level's part of the V-cycle's way up, in one dispatch (laplace_pipe9.glsl): x = x_pre +
// P x_coarse (this level's prolongation weights), then two sweeps of four-colour Gauss-Seidel in the
// reverse order (colours 3 2 1 0 3 2 1 0, the adjoint of the way down). Writes x of the owned rows.
// Window: laplace_window9.glsl. Included with CHANNELS 2 or 4.
#define LAPLACE_STENCIL9_QUADS
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { vec4 a9[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, set = 0, binding = 2) readonly buffer XPre { vec4 x_pre[]; };
layout(std430, set = 0, binding = 3) readonly buffer P { uvec4 pw[]; };
layout(std430, set = 0, binding = 4) readonly buffer XC { vec4 xc[]; };  // coarse quads (padding 0)
layout(std430, set = 0, binding = 5) writeonly buffer X { vec4 xv[]; };

#include "laplace_stencil9.glsl"
#define LAPLACE_ACTIVE_BINDING 6
#include "laplace_pipe9.glsl"
#include "laplace_window9.glsl"

#define LAPLACE_PROLONGATION
#include "laplace_transfer.glsl"

void main()
{
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const Lane l = lane_of(nq, pc.param);
    const int ystart = max(l.y0 - HALO_ROWS, 0), yend = min(l.y1 + HALO_ROWS, pc.height);
    window_clear();
    const int t_last = l.in_domain ? l.y1 + STAGES - 1 : -1;  // an inactive segment writes nothing
    for (int t = max(ystart - 1, 0); t <= t_last; ++t) {
        window_shift();
        const bool loaded = t < yend && l.valid, entries_only = t < ystart;
        const bool values = loaded && !entries_only;
        const int o = t * nq + l.q;
        rs[SLOTS - 1] = load_row9(l.q, t, loaded, nq, plane, rs[SLOTS - 2]);
        vec4 w0, w1, w2, w3;
        quad_pweights(o, values, w0, w1, w2, w3);
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
            if (c >= pc.channels) break;
            bv[SLOTS - 1][c] = values ? b[c * plane + o] : vec4(0.0);
            vec4 x = values ? x_pre[c * plane + o] : vec4(0.0);
            const vec4 correction = prolong_quad(c, l.q, t, values, w0, w1, w2, w3);
            if (values) x += correction;
            xs[SLOTS - 1][c] = x;
        }
        // Stages 1 .. STAGES (colours 3 2 1 0 3 2 1 0) at rows t - 1 .. t - STAGES.
        [[unroll]] for (int k = 1; k <= STAGES; ++k) {
            const int sl = SLOTS - 1 - k, y = t - k;
            if (y < ystart || y >= yend) continue;
            const bvec4 m = bvec4(vec4(colour9(y, 3 - ((k - 1) & 3))) * rs[sl].on);
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                const vec4 cur = xs[sl][c];
                const vec4 v = (bv[sl][c] - neighbours9(rs[sl], xs[sl - 1][c], cur, xs[sl + 1][c])) * rs[sl].inv_c;
                xs[sl][c] = mix(cur, v, m);
            }
        }
        const int y = t - STAGES;
        if (l.core && y >= l.y0 && y < l.y1)
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                xv[c * plane + y * nq + l.q] = xs[1][c];
            }
    }
}
