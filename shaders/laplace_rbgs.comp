#version 450
#extension GL_GOOGLE_include_directive : require
// Red-black Gauss-Seidel smoothing of A x = b on one level (red: (x + y) even). One invocation per
// BLOCK horizontal pairs of cells, so every lane has work in a half sweep.
//   mode 0: first red sweep from x = 0 (red = b / d, black = 0, not free = 0): writes every cell.
//   mode 1: sweep of colour `parity`.
//   mode 2: sweep of colour `parity` reading neighbours as x + (coarse correction of their parent,
//           laplace_attach.comp): the
//           prolongation fused into the first post-smoothing sweep. The cells of the other colour are
//           recomputed by the next sweep, which only reads this colour, so they never need it stored.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 2) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 3) buffer X { float xv[]; };
layout(std430, set = 0, binding = 4) readonly buffer Coarse { float xc[]; };
layout(std430, set = 0, binding = 5) readonly buffer Parent { int parent[]; };  // mode 2

float correction(int j, int oc) { const int p = parent[j]; return p >= 0 ? xc[oc + p] : 0.0; }

void pair_cells(int pair, int y)
{
    const int n = pc.width * pc.height;
    if (pc.mode == 0) {
        for (int k = 0; k < 2; ++k) {
            const int x = 2 * pair + k;
            if (x >= pc.width) break;
            const int i = y * pc.width + x;
            const float s = sink[i];
            const float d = s < 0.0 ? 0.0 : diagonal(w4[i], s);
            const bool red = ((x + y) & 1) == 0;
            [[unroll]] for (int c = 0; c < 4; ++c)
                if (c < pc.channels) xv[c * n + i] = red && d > 0.0 ? b[c * n + i] / d : 0.0;
        }
        return;
    }
    const int x = 2 * pair + ((y + pc.parity) & 1);
    if (x >= pc.width) return;
    const int i = y * pc.width + x;
    const float s = sink[i];
    if (s < 0.0) return;
    const vec4 w = w4[i];
    const float d = diagonal(w, s);
    const ivec4 nb = neighbours(x, y, pc.width, pc.height);
    const int nc = pc.coarse_width * pc.coarse_height;
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int o = c * n;
        vec4 v = vec4(xv[o + nb.x], xv[o + nb.y], xv[o + nb.z], xv[o + nb.w]);
        if (pc.mode == 2) {
            const int oc = c * nc;
            v += vec4(correction(nb.x, oc), correction(nb.y, oc), correction(nb.z, oc), correction(nb.w, oc));
        }
        xv[o + i] = d > 0.0 ? (b[o + i] + dot(w, v)) / d : 0.0;
    }
}

void main()
{
    const int y = int(gl_GlobalInvocationID.y), p0 = block_first(), dp = block_stride();
    if (y >= pc.height) return;
    for (int pair = p0; pair < p0 + BLOCK * dp && 2 * pair < pc.width; pair += dp) pair_cells(pair, y);
}
