#version 450
#extension GL_GOOGLE_include_directive : require
// Next coarser level by aggregation (laplace_aggregate.comp chose each block's member cells) with the
// Galerkin operator P^T A P of piecewise-constant P: a coarse cell is free if its block has a member;
// its edge to a neighbouring block sums the fine edges from members to members of that block, its sink
// the members' sinks. Cuts (w = 0), masks and Dirichlet data so carry down. pc.omega scales the result (kCoarseScale, laplace_gpu.cpp).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer FineW4 { vec4 fine_w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Member { float member[]; };
layout(std430, set = 0, binding = 2) readonly buffer FineSink { float fine_sink[]; };
layout(std430, set = 0, binding = 3) writeonly buffer CoarseW4 { vec4 coarse_w4[]; };
layout(std430, set = 0, binding = 4) writeonly buffer CoarseSink { float coarse_sink[]; };

void main()
{
    const int cx = int(gl_GlobalInvocationID.x), cy = int(gl_GlobalInvocationID.y);
    if (cx >= pc.coarse_width || cy >= pc.coarse_height) return;
    const int x1 = min(2 * cx + 1, pc.width - 1), y1 = min(2 * cy + 1, pc.height - 1);
    bool any = false;
    float s = 0.0;
    vec4 w = vec4(0.0);
    for (int y = 2 * cy; y <= y1; ++y)
        for (int x = 2 * cx; x <= x1; ++x) {
            const int i = y * pc.width + x;
            if (member[i] == 0.0) continue;
            any = true;
            s += fine_sink[i];
            const vec4 wi = fine_w4[i];
            const ivec4 nb = neighbours(x, y, pc.width, pc.height);
            // Left, right, up, down: an edge into another block's member is a coarse edge; edges
            // between members cancel; edges to orphans are left out (an orphan takes the correction
            // of the block it touches, laplace_attach.comp, so its edges mostly fall inside that
            // aggregate; the coarse operator stays SPD, so the V-cycle stays a valid preconditioner).
            const bvec4 leaves = bvec4((x & 1) == 0, (x & 1) == 1, (y & 1) == 0, (y & 1) == 1);
            [[unroll]] for (int d = 0; d < 4; ++d) {
                if (wi[d] == 0.0) continue;
                const bool m = member[nb[d]] != 0.0;
                if (m && leaves[d]) w[d] += wi[d];
            }
        }
    const int ci = cy * pc.coarse_width + cx;
    coarse_w4[ci] = any ? pc.omega * w : vec4(0.0);
    coarse_sink[ci] = any ? pc.omega * s : -1.0;
}
