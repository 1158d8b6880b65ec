#version 450
#extension GL_GOOGLE_include_directive : require
// Jump flooding (Rong & Tan 2006): every pixel keeps the nearest seed (a feature pixel, packed x | y
// << 16; -1 none) among its own and those of the 8 pixels at offsets of +-step.
//   mode 0: init (seed = the pixel itself on features, else -1); pc.invert: of the complement
//   mode 1: one flooding step of size pc.step
//   mode 2: finish: distance to the seed (+inf without one) and its coordinates
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Features { uint feature_words[]; };
layout(std430, set = 0, binding = 1) readonly buffer SeedIn { int seed_in[]; };
layout(std430, set = 0, binding = 2) writeonly buffer SeedOut { int seed_out[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Dist { float dist[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Nearest { float nearest[]; };
layout(push_constant) uniform Push { int width, height, mode, step, invert, with_nearest, pad0, pad1; } pc;

int d2(ivec2 p, int s) { const ivec2 d = p - ivec2(s & 0xffff, s >> 16); return d.x * d.x + d.y * d.y; }

void main()
{
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= pc.width || p.y >= pc.height) return;
    const int i = p.y * pc.width + p.x;
    if (pc.mode == 0) {
        const bool f = (((feature_words[i >> 2] >> (8 * (i & 3))) & 0xffu) != 0u) != (pc.invert != 0);
        seed_out[i] = f ? p.x | (p.y << 16) : -1;
        return;
    }
    int best = seed_in[i];
    if (pc.mode == 2) {
        const int n = pc.width * pc.height;
        dist[i] = best < 0 ? uintBitsToFloat(0x7f800000u) : sqrt(float(d2(p, best)));
        if (pc.with_nearest != 0) {
            nearest[i] = best < 0 ? -1.0 : float(best & 0xffff);
            nearest[n + i] = best < 0 ? -1.0 : float(best >> 16);
        }
        return;
    }
    int best_d2 = best < 0 ? 0x7fffffff : d2(p, best);
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const ivec2 q = p + pc.step * ivec2(dx, dy);
            if ((dx == 0 && dy == 0) || q.x < 0 || q.y < 0 || q.x >= pc.width || q.y >= pc.height) continue;
            const int s = seed_in[q.y * pc.width + q.x];
            if (s < 0) continue;
            const int e = d2(p, s);
            if (e < best_d2) {
                best = s;
                best_d2 = e;
            }
        }
    seed_out[i] = best;
}
