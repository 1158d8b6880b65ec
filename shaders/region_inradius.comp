#version 450
#extension GL_GOOGLE_include_directive : require
// Per region the largest distance of its pixels to a region boundary (render/rounding.hpp
// region_inradius, the CPU reference; `radius` starts at 1.0, the CPU's floor). Non-negative floats
// order as their bits, so atomicMax on the bits; only pixels that are a local maximum among their
// same-region 4-neighbours (one of them holds the region's maximum) take part.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Region { int region[]; };
layout(std430, set = 0, binding = 1) readonly buffer Distance { float dist[]; };
layout(std430, set = 0, binding = 2) buffer Radius { uint radius[]; };  // float bits per region
layout(push_constant) uniform Push { int width, height, groups_x, mode; float strength, pad0, pad1, pad2; } pc;

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int w = pc.width, i = y * w + x, r = region[i];
    const float d = dist[i];
    bool peak = true;
    if (x > 0 && region[i - 1] == r && dist[i - 1] > d) peak = false;
    if (x + 1 < w && region[i + 1] == r && dist[i + 1] > d) peak = false;
    if (y > 0 && region[i - w] == r && dist[i - w] > d) peak = false;
    if (y + 1 < pc.height && region[i + w] == r && dist[i + w] > d) peak = false;
    if (peak) atomicMax(radius[r], floatBitsToUint(d));
}
