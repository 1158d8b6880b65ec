#version 450
#extension GL_GOOGLE_include_directive : require
// Lumo normals from the solved (nx, ny) (render/normals.hpp complete_normals, the CPU reference): in
// shaded labels (nx, ny) pulled back onto the unit disc where solver rounding left it just outside,
// nz = sqrt(max(0, 1 - nx^2 - ny^2)); 0 elsewhere. One lane per pixel; planar buffers.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { int labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };  // per label: shaded, textured
layout(std430, set = 0, binding = 2) readonly buffer Nxy { float nxy[]; };     // 2 planes
layout(std430, set = 0, binding = 3) writeonly buffer Normals { float normals[]; };  // 3 planes
layout(push_constant) uniform Push { int width, height, mode, pad; } pc;

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int plane = pc.width * pc.height;
    const int i = y * pc.width + x;
    vec3 n = vec3(0.0);
    if (flags[labels[i]].x != 0.0) {
        vec2 v = vec2(nxy[i], nxy[i + plane]);
        const float len2 = dot(v, v);
        if (len2 > 1.0) v *= inversesqrt(len2);
        n = vec3(v, sqrt(max(0.0, 1.0 - v.x * v.x - v.y * v.y)));
    }
    normals[i] = n.x;
    normals[i + plane] = n.y;
    normals[i + 2 * plane] = n.z;
}
