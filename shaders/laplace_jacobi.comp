#version 450
#extension GL_GOOGLE_include_directive : require
// Damped Jacobi on one level: x_out = x + omega (b - A x) / d, ping-pong between two buffers; the
// smoother alternative to red-black Gauss-Seidel and the plain-Jacobi baseline on level 0.
//   mode 0: first sweep from x = 0 (x_out = omega b / d).
//   mode 1: sweep.
//   mode 2: sweep of x + (coarse correction of each cell's block): prolongation fused in.
// Every cell is written (not free: 0 on coarse levels, x_in on level 0, which holds Dirichlet values).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 2) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 3) readonly buffer XIn { float xin[]; };
layout(std430, set = 0, binding = 4) writeonly buffer XOut { float xout[]; };
layout(std430, set = 0, binding = 5) readonly buffer Coarse { float xc[]; };
layout(std430, set = 0, binding = 6) readonly buffer Parent { int parent[]; };  // mode 2

float correction(int j, int oc) { const int p = parent[j]; return p >= 0 ? xc[oc + p] : 0.0; }

void cell(int x, int y)
{
    const int n = pc.width * pc.height;
    const int i = y * pc.width + x;
    const float s = sink[i];
    if (s < 0.0) {
        [[unroll]] for (int c = 0; c < 4; ++c)
            if (c < pc.channels) xout[c * n + i] = pc.mode == 0 ? 0.0 : xin[c * n + i];
        return;
    }
    const vec4 w = w4[i];
    const float d = diagonal(w, s);
    const float scale = d > 0.0 ? pc.omega / d : 0.0;
    if (pc.mode == 0) {
        [[unroll]] for (int c = 0; c < 4; ++c)
            if (c < pc.channels) xout[c * n + i] = scale * b[c * n + i];
        return;
    }
    const ivec4 nb = neighbours(x, y, pc.width, pc.height);
    const int nc = pc.coarse_width * pc.coarse_height;

    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int o = c * n;
        vec4 v = vec4(xin[o + nb.x], xin[o + nb.y], xin[o + nb.z], xin[o + nb.w]);
        float self = xin[o + i];
        if (pc.mode == 2) {
            const int oc = c * nc;
            v += vec4(correction(nb.x, oc), correction(nb.y, oc), correction(nb.z, oc), correction(nb.w, oc));
            self += correction(i, oc);
        }
        xout[o + i] = self + scale * (b[o + i] - (d * self - dot(w, v)));
    }
}

void main()
{
    const int y = int(gl_GlobalInvocationID.y), x0 = block_first(), dx = block_stride();
    if (y >= pc.height) return;
    for (int x = x0; x < min(x0 + BLOCK * dx, pc.width); x += dx) cell(x, y);
}
