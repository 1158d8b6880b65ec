#version 450
#extension GL_GOOGLE_include_directive : require
// Exact solve on the coarsest level (at most 64 cells): one workgroup assembles the dense matrix in
// shared memory, factors it (Cholesky; cells that are not free get identity rows) and substitutes for
// every channel. A fixed, exact coarse solve keeps the V-cycle a symmetric preconditioner.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Sink { float sink[]; };
layout(std430, set = 0, binding = 2) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 3) writeonly buffer X { float xv[]; };

const int MAX_CELLS = 64;
shared float a[MAX_CELLS * MAX_CELLS];  // row-major, lower triangle used
shared float y[4 * MAX_CELLS];

void main()
{
    const int n = pc.width * pc.height;
    const int i = int(gl_LocalInvocationIndex);
    const bool mine = i < n;
    bool is_free = false;
    if (mine) {
        for (int j = 0; j < n; ++j) a[i * MAX_CELLS + j] = 0.0;
        const float s = sink[i];
        is_free = s >= 0.0;
        if (is_free) {
            const vec4 w = w4[i];
            const int x = i % pc.width, yy = i / pc.width;
            const ivec4 nb = neighbours(x, yy, pc.width, pc.height);
            // Lower triangle only (j < i): the factorisation reads nothing else.
            if (w.x > 0.0 && nb.x < i) a[i * MAX_CELLS + nb.x] = -w.x;
            if (w.z > 0.0 && nb.z < i) a[i * MAX_CELLS + nb.z] = -w.z;
            a[i * MAX_CELLS + i] = diagonal(w, s);
        } else {
            a[i * MAX_CELLS + i] = 1.0;
        }
        for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + i] = is_free && c < pc.channels ? b[c * n + i] : 0.0;
    }
    barrier();
    for (int k = 0; k < n; ++k) {
        if (i == k) a[k * MAX_CELLS + k] = sqrt(max(a[k * MAX_CELLS + k], 1e-30));
        barrier();
        if (mine && i > k) a[i * MAX_CELLS + k] /= a[k * MAX_CELLS + k];
        barrier();
        if (mine && i > k)
            for (int j = k + 1; j <= i; ++j) a[i * MAX_CELLS + j] -= a[i * MAX_CELLS + k] * a[j * MAX_CELLS + k];
        barrier();
    }
    for (int k = 0; k < n; ++k) {  // L y = b
        if (i == k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + k] /= a[k * MAX_CELLS + k];
        barrier();
        if (mine && i > k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + i] -= a[i * MAX_CELLS + k] * y[c * MAX_CELLS + k];
        barrier();
    }
    for (int k = n - 1; k >= 0; --k) {  // L^T x = y
        if (i == k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + k] /= a[k * MAX_CELLS + k];
        barrier();
        if (mine && i < k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + i] -= a[k * MAX_CELLS + i] * y[c * MAX_CELLS + k];
        barrier();
    }
    if (mine)
        for (int c = 0; c < 4; ++c)
            if (c < pc.channels) xv[c * n + i] = is_free ? y[c * MAX_CELLS + i] : 0.0;
}
