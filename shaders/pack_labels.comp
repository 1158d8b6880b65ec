#version 450
#extension GL_GOOGLE_include_directive : require
// A label pass shown as colours (ops/pack_rgba8.hpp label_color, the CPU reference: the same integer
// arithmetic). One lane per pixel.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { int labels[]; };
layout(rgba8, set = 0, binding = 1) writeonly uniform image2D dst;
layout(push_constant) uniform Push { int width, height, pad0, pad1; } pc;

uvec3 label_color(int label)
{
    if (label <= 0) return uvec3(0u);
    const uint hue = (uint(label) * 137u) % 360u;
    const uint v = (label % 2) != 0 ? 255u : 170u;
    const uint sector = hue / 60u, f = (hue % 60u) * 255u / 60u;
    const uint p = v * 77u / 255u, q = v * (255u - 178u * f / 255u) / 255u, t = v * (255u - 178u * (255u - f) / 255u) / 255u;
    if (sector == 0u) return uvec3(v, t, p);
    if (sector == 1u) return uvec3(q, v, p);
    if (sector == 2u) return uvec3(p, v, t);
    if (sector == 3u) return uvec3(p, q, v);
    if (sector == 4u) return uvec3(t, p, v);
    return uvec3(v, p, q);
}

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    imageStore(dst, ivec2(x, y), vec4(vec3(label_color(labels[y * pc.width + x])) / 255.0, 1.0));
}
