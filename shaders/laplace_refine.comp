#version 450
#extension GL_GOOGLE_include_directive : require
// The fp64 solution of mixed-precision iterative refinement:
//   mode 0: x64 = x (every cell: Dirichlet values included)
//   mode 1: x64 += e at free cells
//   mode 2: x = float(x64) at free cells
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 1) readonly buffer E { float e[]; };
layout(std430, set = 0, binding = 2) buffer X { float xv[]; };
layout(std430, set = 0, binding = 3) buffer X64 { double x64[]; };

void refine(int i, int n)
{
    const bool is_free = sink[i] >= 0.0;
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int k = c * n + i;
        if (pc.mode == 0) x64[k] = double(xv[k]);
        else if (pc.mode == 1 && is_free) x64[k] += double(e[k]);
        else if (pc.mode == 2 && is_free) xv[k] = float(x64[k]);
    }
}

void main()
{
    const int y = int(gl_GlobalInvocationID.y), x0 = block_first(), dx = block_stride();
    if (y >= pc.height) return;
    const int n = pc.width * pc.height;
    for (int x = x0; x < min(x0 + BLOCK * dx, pc.width); x += dx) refine(y * pc.width + x, n);
}
