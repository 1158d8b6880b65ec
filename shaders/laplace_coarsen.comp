#version 450
#extension GL_GOOGLE_include_directive : require
// Next coarser level by aggregation of 2x2 blocks (1x2 or 2x1 where a side is odd or 1 wide), with the
// Galerkin operator P^T A P of piecewise-constant P: a coarse cell is free if any child is; its edge to
// the next block sums the fine edges crossing between the blocks (edges inside a block cancel); its
// sink sums the children's. Cuts (w = 0), masks and Dirichlet data are so carried down exactly.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer FineW4 { vec4 fine_w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer FineSink { float fine_sink[]; };
layout(std430, set = 0, binding = 2) writeonly buffer CoarseW4 { vec4 coarse_w4[]; };
layout(std430, set = 0, binding = 3) writeonly buffer CoarseSink { float coarse_sink[]; };

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= pc.coarse_width || cy >= pc.coarse_height) return;
    const int x0 = 2 * cx, x1 = min(2 * cx + 1, pc.width - 1);
    const int y0 = 2 * cy, y1 = min(2 * cy + 1, pc.height - 1);
    bool any_free = false;
    float s = 0.0;
    vec4 w = vec4(0.0);
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const int i = y * pc.width + x;
            const float si = fine_sink[i];
            if (si < 0.0) continue;
            any_free = true;
            s += si;
            const vec4 wi = fine_w4[i];
            if (x == x0) w.x += wi.x;
            if (x == x1) w.y += wi.y;
            if (y == y0) w.z += wi.z;
            if (y == y1) w.w += wi.w;
        }
    const int ci = cy * pc.coarse_width + cx;
    // pc.omega scales the Galerkin operator (see kLaplaceCoarseScale in laplace_gpu.cpp).
    coarse_w4[ci] = any_free ? pc.omega * w : vec4(0.0);
    coarse_sink[ci] = any_free ? pc.omega * s : -1.0;
}
