#version 450
#extension GL_GOOGLE_include_directive : require
// Conjugate-gradient vector updates on level 0, per channel with the scalars of the state buffer:
//   mode 0: e += alpha p, r -= alpha q   (a = p, b = q, e, r)
//   mode 1: p = z + beta p               (a = z, e = p; b and r unused)
//   mode 2: p = z                        (first iteration)
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer State { LaplaceState state; };
layout(std430, set = 0, binding = 1) readonly buffer A { float a[]; };
layout(std430, set = 0, binding = 2) readonly buffer Bv { float bv[]; };
layout(std430, set = 0, binding = 3) buffer E { float e[]; };
layout(std430, set = 0, binding = 4) buffer R { float r[]; };

void update(int i, int n)
{
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int k = c * n + i;
        if (pc.mode == 0) {
            const float alpha = state.alpha[c];
            e[k] += alpha * a[k];
            r[k] -= alpha * bv[k];
        } else if (pc.mode == 1) {
            e[k] = a[k] + state.beta[c] * e[k];
        } else {
            e[k] = a[k];
        }
    }
}

void main()
{
    const int y = int(gl_GlobalInvocationID.y), x0 = block_first(), dx = block_stride();
    if (y >= pc.height) return;
    const int n = pc.width * pc.height;
    for (int x = x0; x < min(x0 + BLOCK * dx, pc.width); x += dx) update(y * pc.width + x, n);
}
