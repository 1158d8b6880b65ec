#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Per region the largest distance of its pixels to a region boundary (render/rounding.hpp
// region_inradius, the CPU reference; `radius` starts at 1.0, the CPU's floor). Non-negative floats
// order as their bits, so atomicMax on the bits; only pixels that are a local maximum among their
// same-region 4-neighbours (one of them holds the region's maximum) take part. Four pixels per lane
// (planar4.glsl): the left and right neighbours are the lane's own but for one pixel on each side,
// the up and down ones the four of the rows above and below.
#include "common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Region { ivec4 region[]; };
layout(std430, set = 0, binding = 1) readonly buffer Distance { vec4 dist[]; };
layout(std430, set = 0, binding = 2) buffer Radius { uint radius[]; };  // float bits per region
layout(push_constant) uniform Push { int width, height, groups_x, mode; float strength, pad0, pad1, pad2; } pc;

PLANAR4_LOAD(ivec4, region)
PLANAR4_LOAD(vec4, dist)

void main()
{
    const int w = pc.width, plane = w * pc.height;
    const int i = planar4_first(), n = planar4_count(i, plane);
    if (n <= 0) return;
    const ivec4 r = region_load4(i, n);
    const vec4 d = dist_load4(i, n);
    // Neighbours: region -1 stands for none (every pixel has a region >= 0).
    const int rl = i > 0 ? region[(i - 1) >> 2][(i - 1) & 3] : -1;
    const float dl = i > 0 ? dist[(i - 1) >> 2][(i - 1) & 3] : 0.0;
    const int rr = i + 4 < plane ? region[(i + 4) >> 2][(i + 4) & 3] : -1;
    const float dr = i + 4 < plane ? dist[(i + 4) >> 2][(i + 4) & 3] : 0.0;
    // Above: all four once past the first row; a quad that starts in it (general variant: it may end
    // in the second) has neighbours above only for its pixels past the row. Below: a prefix.
    ivec4 ru = ivec4(-1), rd = ivec4(-1);
    vec4 du = vec4(0.0), dd = vec4(0.0);
    if (i >= w) {
        ru = region_load4(i - w, n), du = dist_load4(i - w, n);
    } else if (!PLANAR4_ALIGNED) {
        [[unroll]] for (int k = 1; k < 4; ++k) {
            const int j = i + k - w;
            if (k < n && j >= 0) ru[k] = region[j >> 2][j & 3], du[k] = dist[j >> 2][j & 3];
        }
    }
    const int nd = clamp(plane - (i + w), 0, 4);
    if (nd > 0) rd = region_load4(i + w, nd), dd = dist_load4(i + w, nd);
    [[unroll]] for (int k = 0; k < 4; ++k) {
        if (k >= n) break;
        const int x = (i + k) % w;
        const int left_r = k > 0 ? r[k - 1] : rl, right_r = k < 3 ? r[k + 1] : rr;
        const float left_d = k > 0 ? d[k - 1] : dl, right_d = k < 3 ? d[k + 1] : dr;
        bool peak = true;
        if (x > 0 && left_r == r[k] && left_d > d[k]) peak = false;
        if (x + 1 < w && right_r == r[k] && right_d > d[k]) peak = false;
        if (ru[k] == r[k] && du[k] > d[k]) peak = false;
        if (rd[k] == r[k] && dd[k] > d[k]) peak = false;
        if (peak) atomicMax(radius[r[k]], floatBitsToUint(d[k]));
    }
}
