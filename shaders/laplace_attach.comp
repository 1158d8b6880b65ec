#version 450
#extension GL_GOOGLE_include_directive : require
// The coarse cell each fine cell takes its correction from (and restricts its residual to): its own
// block's for members; for an orphan (laplace_aggregate.comp) the block of its first neighbour, in
// the order left, right, up, down, that is a member of another block and joined by an edge with w > 0;
// -1 for cells that are not free or touch no such neighbour (left to the smoother).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer W4 { vec4 w4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Member { float member[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Parent { int parent[]; };

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int i = y * pc.width + x;
    int p = -1;
    if (member[i] != 0.0) {
        p = (y >> 1) * pc.coarse_width + (x >> 1);
    } else {
        const vec4 w = w4[i];  // 0 unless both ends are free
        const ivec2 nbs[4] = ivec2[4](ivec2(x - 1, y), ivec2(x + 1, y), ivec2(x, y - 1), ivec2(x, y + 1));
        for (int d = 0; d < 4 && p < 0; ++d) {
            const ivec2 q = nbs[d];
            if (w[d] > 0.0 && (q.x >> 1 != x >> 1 || q.y >> 1 != y >> 1) && member[q.y * pc.width + q.x] != 0.0)
                p = (q.y >> 1) * pc.coarse_width + (q.x >> 1);
        }
    }
    parent[i] = p;
}
