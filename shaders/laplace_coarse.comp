#version 450
#extension GL_GOOGLE_include_directive : require
// The coarsest level (at most MAX_CELLS cells) solved exactly, in one workgroup of MAX_CELLS lanes:
//   mode 0 (factor, at setup): the dense matrix of the nine-point operator (laplace_stencil9.glsl;
//          inactive cells get identity rows) and its Cholesky factor L into `factor` (row-major, lower);
//   mode 1 (solve, per V-cycle): x = L^-T L^-1 b for every channel; writes every padded cell (padding 0).
// A fixed, exact coarse solve keeps the V-cycle a symmetric preconditioner.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { float a[]; };
layout(std430, set = 0, binding = 1) buffer Factor { float factor[]; };
layout(std430, set = 0, binding = 2) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 3) writeonly buffer X { float xv[]; };

const int MAX_CELLS = 64;  // kLaplaceCoarseCells in laplace_kernels.hpp
shared float m[MAX_CELLS * MAX_CELLS];
shared float y[4 * MAX_CELLS];

#include "laplace_stencil9.glsl"

void main()
{
    const int n = pc.width * pc.height;
    const int s = plane_cells(pc.width, pc.height);
    const int i = int(gl_LocalInvocationIndex);
    const bool mine = i < n;
    const int ix = mine ? i % pc.width : 0, iy = mine ? i / pc.width : 0;
    const int pi = cell_index(ix, iy, pc.width);
    const bool live = mine && a[A_C * s + pi] > 0.0;
    if (pc.mode == 0) {
        if (mine) {
            for (int j = 0; j < n; ++j) m[i * MAX_CELLS + j] = 0.0;
            if (live) {
                // Lower triangle only (W, N, NW, NE: smaller indices); the factorisation reads nothing else.
                m[i * MAX_CELLS + i] = a[A_C * s + pi];
                if (ix > 0) m[i * MAX_CELLS + i - 1] = ENTRY(a, A_E, ix - 1, iy);
                if (iy > 0) {
                    m[i * MAX_CELLS + i - pc.width] = ENTRY(a, A_S, ix, iy - 1);
                    if (ix > 0) m[i * MAX_CELLS + i - pc.width - 1] = ENTRY(a, A_SE, ix - 1, iy - 1);
                    if (ix + 1 < pc.width) m[i * MAX_CELLS + i - pc.width + 1] = ENTRY(a, A_SW, ix + 1, iy - 1);
                }
            } else {
                m[i * MAX_CELLS + i] = 1.0;
            }
        }
        barrier();
        for (int k = 0; k < n; ++k) {
            if (i == k) m[k * MAX_CELLS + k] = sqrt(max(m[k * MAX_CELLS + k], 1e-30));
            barrier();
            if (mine && i > k) m[i * MAX_CELLS + k] /= m[k * MAX_CELLS + k];
            barrier();
            if (mine && i > k)
                for (int j = k + 1; j <= i; ++j) m[i * MAX_CELLS + j] -= m[i * MAX_CELLS + k] * m[j * MAX_CELLS + k];
            barrier();
        }
        if (mine)
            for (int j = 0; j <= i; ++j) factor[i * MAX_CELLS + j] = m[i * MAX_CELLS + j];
        return;
    }
    if (mine) {
        for (int j = 0; j <= i; ++j) m[i * MAX_CELLS + j] = factor[i * MAX_CELLS + j];
        for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + i] = live && c < pc.channels ? b[c * s + pi] : 0.0;
    }
    barrier();
    for (int k = 0; k < n; ++k) {  // L y = b
        if (i == k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + k] /= m[k * MAX_CELLS + k];
        barrier();
        if (mine && i > k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + i] -= m[i * MAX_CELLS + k] * y[c * MAX_CELLS + k];
        barrier();
    }
    for (int k = n - 1; k >= 0; --k) {  // L^T x = y
        if (i == k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + k] /= m[k * MAX_CELLS + k];
        barrier();
        if (mine && i < k)
            for (int c = 0; c < 4; ++c) y[c * MAX_CELLS + i] -= m[k * MAX_CELLS + i] * y[c * MAX_CELLS + k];
        barrier();
    }
    const int pitch = 4 * quads_per_row(pc.width);
    for (int k = i; k < s; k += MAX_CELLS) {
        const int xk = k % pitch, yk = k / pitch;
        const bool real = xk < pc.width && a[A_C * s + k] > 0.0;
        for (int c = 0; c < 4; ++c)
            if (c < pc.channels) xv[c * s + k] = real ? y[c * MAX_CELLS + yk * pc.width + xk] : 0.0;
    }
}
