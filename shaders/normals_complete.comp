#version 450
#extension GL_GOOGLE_include_directive : require
// Lumo normals from the solved (nx, ny) (render/normals.hpp complete_normals, the CPU reference): in
// shaded labels nz = sqrt(1 - nx^2 - ny^2), except on the rim (|n|^2 >= 1 - 1e-6: the silhouettes, or
// solver rounding past them), where (nx, ny) is normalised and nz = 0; 0 elsewhere. One lane per
// pixel; planar buffers.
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
        // On the rim (|n|^2 within 1e-6 of 1, kRimLength2 in render/normals.hpp): in the image plane.
        if (len2 >= 1.0 - 1e-6)
            n = vec3(v / sqrt(len2), 0.0);
        else
            n = vec3(v, sqrt(1.0 - len2));
    }
    normals[i] = n.x;
    normals[i + plane] = n.y;
    normals[i + 2 * plane] = n.z;
}
