#version 450
#extension GL_GOOGLE_include_directive : require
// Residual of the fine level restricted to the next coarser one (P^T (b - A x)): each coarse cell sums
// the residuals of the fine cells whose parent it is (laplace_attach.comp). pc.width/height: fine grid.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 2) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 3) readonly buffer X { float xv[]; };
layout(std430, set = 0, binding = 4) readonly buffer Parent { int parent[]; };
layout(std430, set = 0, binding = 5) writeonly buffer CoarseB { float bc[]; };

float acc[4] = float[4](0.0, 0.0, 0.0, 0.0);

void add_residual(int x, int y, int ci)
{
    if (x < 0 || y < 0 || x >= pc.width || y >= pc.height) return;
    const int i = y * pc.width + x;
    if (parent[i] != ci) return;
    const int n = pc.width * pc.height;
    const vec4 w = w4[i];
    const float d = diagonal(w, sink[i]);
    const ivec4 nb = neighbours(x, y, pc.width, pc.height);
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int o = c * n;
        const vec4 v = vec4(xv[o + nb.x], xv[o + nb.y], xv[o + nb.z], xv[o + nb.w]);
        acc[c] += b[o + i] - (d * xv[o + i] - dot(w, v));
    }
}

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= pc.coarse_width || cy >= pc.coarse_height) return;
    const int ci = cy * pc.coarse_width + cx;
    const int x0 = 2 * cx, y0 = 2 * cy;
    // The block's cells, then the ring around it (orphans of neighbouring blocks attached here).
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) add_residual(x0 + dx, y0 + dy, ci);
    for (int k = 0; k < 2; ++k) {
        add_residual(x0 - 1, y0 + k, ci);
        add_residual(x0 + 2, y0 + k, ci);
        add_residual(x0 + k, y0 - 1, ci);
        add_residual(x0 + k, y0 + 2, ci);
    }
    const int nc = pc.coarse_width * pc.coarse_height;
    [[unroll]] for (int c = 0; c < 4; ++c)
        if (c < pc.channels) bc[c * nc + ci] = acc[c];
}
