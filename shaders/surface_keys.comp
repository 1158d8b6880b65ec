#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Per pixel the (group, level) of its region (render/depth.hpp), for the normal problem's silhouette
// tests (normal_problem.comp, normal_rim.comp): one read per neighbour instead of two dependent ones.
// Four pixels per lane (planar4.glsl); the keys are interleaved, two pixels per ivec4.
#include "common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Region { ivec4 region[]; };
layout(std430, set = 0, binding = 1) readonly buffer Table { ivec2 table[]; };  // per region: group, level
layout(std430, set = 0, binding = 2) writeonly buffer Keys { ivec4 keys[]; };
layout(push_constant) uniform Push { int width, height, groups_x, mode; float strength, pad0, pad1, pad2; } pc;

PLANAR4_LOAD(ivec4, region)

void main()
{
    const int i = planar4_first(), n = planar4_count(i, pc.width * pc.height);
    if (n <= 0) return;
    const ivec4 r = region_load4(i, n);
    ivec2 k[4];
    [[unroll]] for (int j = 0; j < 4; ++j) k[j] = j < n ? table[r[j]] : ivec2(0);
    const int q = i >> 1;  // the ivec4 holding pixels i and i + 1
    if (PLANAR4_ALIGNED || n == 4) {
        keys[q] = ivec4(k[0], k[1]);
        keys[q + 1] = ivec4(k[2], k[3]);
    } else {
        keys[q].xy = k[0];
        if (n > 1) keys[q].zw = k[1];
        if (n > 2) keys[q + 1].xy = k[2];
    }
}
