#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Lumo normals from the solved (nx, ny) (render/normals.hpp complete_normals, the CPU reference): in
// shaded labels nz = sqrt(1 - nx^2 - ny^2), except on the rim (|n|^2 >= 1 - 1e-6: the silhouettes, or
// solver rounding past them), where (nx, ny) is normalised and nz = 0; 0 elsewhere. Four pixels per
// lane (planar4.glsl).
#include "common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { ivec4 labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };  // per label: shaded, textured
layout(std430, set = 0, binding = 2) readonly buffer Nxy { vec4 nxy[]; };     // 2 planes
layout(std430, set = 0, binding = 3) writeonly buffer Normals { vec4 normals[]; };  // 3 planes
layout(push_constant) uniform Push { int width, height, mode, pad; } pc;

PLANAR4_LOAD(ivec4, labels)
PLANAR4_LOAD(vec4, nxy)
PLANAR4_STORE(vec4, normals)

void main()
{
    const int plane = pc.width * pc.height;
    const int i = planar4_first(), n = planar4_count(i, plane);
    if (n <= 0) return;
    const ivec4 l = labels_load4(i, n);
    const vec4 x = nxy_load4(i, n), y = nxy_load4(i + plane, n);
    vec4 nx = vec4(0.0), ny = vec4(0.0), nz = vec4(0.0);
    [[unroll]] for (int k = 0; k < 4; ++k) {
        if (k >= n || flags[l[k]].x == 0.0) continue;
        const vec2 v = vec2(x[k], y[k]);
        const float len2 = dot(v, v);
        // On the rim (|n|^2 within 1e-6 of 1, kRimLength2 in render/normals.hpp): in the image plane.
        const vec3 m = len2 >= 1.0 - 1e-6 ? vec3(v / sqrt(len2), 0.0) : vec3(v, sqrt(1.0 - len2));
        nx[k] = m.x, ny[k] = m.y, nz[k] = m.z;
    }
    normals_store4(i, n, nx);
    normals_store4(i + plane, n, ny);
    normals_store4(i + 2 * plane, n, nz);
}
