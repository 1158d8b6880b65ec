#version 450
#extension GL_GOOGLE_include_directive : require
// Residual of the fine level restricted to the next coarser one (P^T (b - A x)): each coarse cell sums
// the residuals of its free children. pc.width/height: fine grid.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 2) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 3) readonly buffer X { float xv[]; };
layout(std430, set = 0, binding = 4) writeonly buffer CoarseB { float bc[]; };

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= pc.coarse_width || cy >= pc.coarse_height) return;
    const int n = pc.width * pc.height;
    const int x0 = 2 * cx, x1 = min(2 * cx + 1, pc.width - 1);
    const int y0 = 2 * cy, y1 = min(2 * cy + 1, pc.height - 1);
    float acc[4] = float[4](0.0, 0.0, 0.0, 0.0);
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const int i = y * pc.width + x;
            const float s = sink[i];
            if (s < 0.0) continue;
            const vec4 w = w4[i];
            const float d = diagonal(w, s);
            const ivec4 nb = neighbours(x, y, pc.width, pc.height);
            [[unroll]] for (int c = 0; c < 4; ++c) {
                if (c >= pc.channels) break;
                const int o = c * n;
                const vec4 v = vec4(xv[o + nb.x], xv[o + nb.y], xv[o + nb.z], xv[o + nb.w]);
                acc[c] += b[o + i] - (d * xv[o + i] - dot(w, v));
            }
        }
    const int ci = cy * pc.coarse_width + cx;
    const int nc = pc.coarse_width * pc.coarse_height;
    [[unroll]] for (int c = 0; c < 4; ++c)
        if (c < pc.channels) bc[c * nc + ci] = acc[c];
}
