#version 450
#extension GL_GOOGLE_include_directive : require
// Per pixel the (group, level) of its region (render/depth.hpp), for the normal problem's silhouette
// tests (normal_problem.comp, normal_rim.comp): one read per neighbour instead of two dependent ones.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Region { int region[]; };
layout(std430, set = 0, binding = 1) readonly buffer Table { ivec2 table[]; };  // per region: group, level
layout(std430, set = 0, binding = 2) writeonly buffer Keys { ivec2 keys[]; };
layout(push_constant) uniform Push { int width, height, groups_x, mode; float strength, pad0, pad1, pad2; } pc;

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int i = y * pc.width + x;
    keys[i] = table[region[i]];
}
