// The level-0 half of a V-cycle's way up, in one dispatch (laplace_pipe0.glsl): z = z_pre + P x_coarse
// (the coarse correction, laplace_pweights0.comp's weights), then four red-black half-sweeps on
// A z = r (black, red, black, red) and per workgroup the partial sums of r.r (slot 0) and r.z (slot 1)
// for the conjugate gradients. Writes z of the owned rows. Window: rows t - 5 .. t (slots 0 .. 5).
#include "laplace_common.glsl"
#include "laplace_reduce.glsl"


layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer R { vec4 r_in[]; };
layout(std430, set = 0, binding = 2) readonly buffer ZPre { vec4 z_pre[]; };
layout(std430, set = 0, binding = 3) readonly buffer P { uvec4 pw[]; };  // two cells' weights per uvec4
layout(std430, set = 0, binding = 4) readonly buffer XC { vec4 xc[]; };  // coarse quads (padding 0)
layout(std430, set = 0, binding = 5) writeonly buffer Z { vec4 zv[]; };
layout(std430, set = 0, binding = 6) writeonly buffer Partials { vec4 partials[]; };

#include "laplace_pipe0.glsl"

const int SLOTS = 6;
Row0 rs[SLOTS];
vec4 rv[SLOTS][CHANNELS];
vec4 zs[SLOTS][CHANNELS];

#define LAPLACE_PROLONGATION
#include "laplace_transfer.glsl"

void main()
{
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const Lane l = lane_of(nq, pc.param);
    const int ystart = max(l.y0 - 4, 0), yend = min(l.y1 + 4, pc.height);
    [[unroll]] for (int i = 0; i < SLOTS; ++i) {
        rs[i] = empty_row0();
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) rv[i][c] = zs[i][c] = vec4(0.0);
    }
    vec4 rr = vec4(0.0), rz = vec4(0.0);
    const int t_last = l.in_domain ? l.y1 + 3 : ystart - 1;  // an inactive segment sums and writes nothing
    for (int t = ystart; t <= t_last; ++t) {
        [[unroll]] for (int i = 0; i + 1 < SLOTS; ++i) {
            rs[i] = rs[i + 1];
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) rv[i][c] = rv[i + 1][c], zs[i][c] = zs[i + 1][c];
        }
        // Row t: load and add the coarse correction.
        const bool loaded = t < yend && l.valid;
        const int o = t * nq + l.q;
        const uvec4 word = loaded ? coef[o] : uvec4(0u);
        rs[5] = row0(word, rs[4].wd, left_word_of(word, t * nq, l, t < yend));
        vec4 w0, w1, w2, w3;
        quad_pweights(o, loaded, w0, w1, w2, w3);
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
            if (c >= pc.channels) break;
            rv[5][c] = loaded ? r_in[c * plane + o] : vec4(0.0);
            vec4 z = loaded ? z_pre[c * plane + o] : vec4(0.0);
            const vec4 correction = prolong_quad(c, l.q, t, loaded, w0, w1, w2, w3);
            if (loaded) z += correction;
            zs[5][c] = z;
        }
        // Rows t - 1 .. t - 4: black, red, black, red.
        [[unroll]] for (int k = 1; k <= 4; ++k) {
            const int sl = 5 - k, y = t - k;
            if (y < ystart || y >= yend) continue;
            const vec4 m = rs[sl].on * colour_mask(y, k & 1);
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                const vec4 cur = zs[sl][c];
                const vec4 v = (rv[sl][c] + neighbours0(rs[sl], cur, zs[sl - 1][c], zs[sl + 1][c])) * rs[sl].inv_d;
                zs[sl][c] = mix(cur, v, m);
            }
        }
        // Row t - 4 is final.
        const int y = t - 4;
        if (l.core && y >= l.y0 && y < l.y1)
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                zv[c * plane + y * nq + l.q] = zs[1][c];
                rr[c] += dot(rv[1][c], rv[1][c]);
                rz[c] += dot(rv[1][c], zs[1][c]);
            }
    }
    WRITE_GROUP_SUMS(partials, rr, rz)
}
