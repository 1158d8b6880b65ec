#version 450
#extension GL_GOOGLE_include_directive : require
// Exact solve on the coarsest level (at most 64 cells): one workgroup assembles the dense matrix in
// shared memory, factors it (Cholesky; cells that are not free get identity rows) and substitutes for
// every channel. A fixed, exact coarse solve keeps the V-cycle a symmetric preconditioner. Writes every
// cell of the padded level (padding: 0).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { float coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 2) writeonly buffer X { float xv[]; };

const int MAX_CELLS = 64;
shared float a[MAX_CELLS * MAX_CELLS];  // row-major, lower triangle used
shared float y[4 * MAX_CELLS];

void main()
{
    const int n = pc.width * pc.height;
    const int s = plane_cells(pc.width, pc.height);
    const int i = int(gl_LocalInvocationIndex);
    const bool mine = i < n;
    const int pi = mine ? cell_index(i % pc.width, i / pc.width, pc.width) : 0;
    bool is_free = false;
    if (mine) {
        for (int j = 0; j < n; ++j) a[i * MAX_CELLS + j] = 0.0;
        const float sink = coef[SINK * s + pi];
        is_free = sink >= 0.0;
        if (is_free) {
            const vec4 w = vec4(coef[LEFT * s + pi], coef[RIGHT * s + pi], coef[UP * s + pi], coef[DOWN * s + pi]);
            // Lower triangle only (left and up neighbours): the factorisation reads nothing else.
            if (w.x > 0.0) a[i * MAX_CELLS + i - 1] = -w.x;
            if (w.z > 0.0) a[i * MAX_CELLS + i - pc.width] = -w.z;
            a[i * MAX_CELLS + i] = diagonal(w, sink);
        } else {
            a[i * MAX_CELLS + i] = 1.0;
        }
        for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + i] = is_free && c < pc.channels ? b[c * s + pi] : 0.0;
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
    // Every padded cell: the real ones from the solve, padding 0 (at most 4 cells per row of padding).
    for (int k = i; k < s; k += MAX_CELLS) {
        const int xk = k % (4 * quads_per_row(pc.width)), yk = k / (4 * quads_per_row(pc.width));
        const bool real = xk < pc.width;
        const int cell = yk * pc.width + xk;
        for (int c = 0; c < 4; ++c)
            if (c < pc.channels) xv[c * s + k] = real && coef[SINK * s + k] >= 0.0 ? y[c * MAX_CELLS + cell] : 0.0;
    }
}
