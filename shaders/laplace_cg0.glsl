// The level-0 conjugate-gradient step around the V-cycle, in one dispatch (laplace_pipe0.glsl):
//   mode bit 1 (first direction): p = z; otherwise e += alpha p_in (the step of the previous
//   iteration, so it needs no pass of its own) and p = z + beta p_in;
// then q = A p and per workgroup the partial sums of p.q (slot 0) for the step length. Writes p_out
// and e of the owned rows (p ping-pongs: other workgroups still read p_in); q is not stored: the next
// way down (laplace_pre0.glsl) computes it again for r -= alpha q. Window: rows t - 2 .. t.
#include "laplace_common.glsl"
#include "laplace_state.glsl"
#include "laplace_reduce.glsl"


layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer State { LaplaceState state; };
layout(std430, set = 0, binding = 2) readonly buffer Z { vec4 zv[]; };
layout(std430, set = 0, binding = 3) readonly buffer PIn { vec4 p_in[]; };
layout(std430, set = 0, binding = 4) writeonly buffer POut { vec4 p_out[]; };
layout(std430, set = 0, binding = 5) buffer E { vec4 e[]; };
layout(std430, set = 0, binding = 6) writeonly buffer Partials { vec4 partials[]; };

#include "laplace_pipe0.glsl"

const int SLOTS = 3;
Row0 rs[SLOTS];
vec4 ps[SLOTS][CHANNELS];

void main()
{
    const int nq = quads_per_row(pc.width), plane = plane_quads(pc.width, pc.height);
    const Lane l = lane_of(nq, pc.param);
    const bool first = (pc.mode & 2) != 0;
    const int ystart = max(l.y0 - 1, 0), yend = min(l.y1 + 1, pc.height);
    [[unroll]] for (int i = 0; i < SLOTS; ++i) {
        rs[i] = empty_row0();
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) ps[i][c] = vec4(0.0);
    }
    vec4 pq = vec4(0.0);
    const int t_last = l.in_domain ? l.y1 : ystart - 1;  // an inactive segment sums and writes nothing
    for (int t = ystart; t <= t_last; ++t) {
        [[unroll]] for (int i = 0; i + 1 < SLOTS; ++i) {
            rs[i] = rs[i + 1];
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) ps[i][c] = ps[i + 1][c];
        }
        const bool loaded = t < yend && l.valid;
        const bool owned = l.core && t >= l.y0 && t < l.y1;
        const int o = t * nq + l.q;
        const uvec4 word = loaded ? coef[o] : uvec4(0u);
        rs[2] = row0(word, rs[1].wd, left_word_of(word, t * nq, l, t < yend));
        [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
            if (c >= pc.channels) break;
            vec4 p = vec4(0.0);
            if (loaded) {
                const int k = c * plane + o;
                p = zv[k];
                if (!first) {
                    const vec4 old = p_in[k];
                    p += state.beta[c] * old;
                    if (owned) e[k] += state.alpha[c] * old;
                }
                if (owned) p_out[k] = p;
            }
            ps[2][c] = p;
        }
        const int y = t - 1;
        if (y >= ystart && y < yend) {
            const Row0 s = rs[1];
            const bool mine = l.core && y >= l.y0 && y < l.y1;
            [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
                if (c >= pc.channels) break;
                const vec4 p = ps[1][c];
                const vec4 qi = s.on * (s.d * p - neighbours0(s, p, ps[0][c], ps[2][c]));
                if (mine) pq[c] += dot(p, qi);
            }
        }
    }
    WRITE_GROUP_SUMS(partials, pq, vec4(0.0))
}
