#version 450
#extension GL_GOOGLE_include_directive : require
// The composite pass of a rendered frame (render/composite.hpp): base colour x shading x ambient
// occlusion x line art; transparent labels stay paper. One lane per pixel; planar buffers.
#include "common.glsl"

layout(set = 0, binding = 0) uniform sampler2D envmap;
layout(std430, set = 0, binding = 1) readonly buffer Labels { int labels[]; };
layout(std430, set = 0, binding = 2) readonly buffer Table { vec4 table[]; };  // rgb, mode
layout(std430, set = 0, binding = 3) readonly buffer Depth { float depth[]; };
layout(std430, set = 0, binding = 4) readonly buffer Blurred { float blurred[]; };
layout(std430, set = 0, binding = 5) readonly buffer Normals { float normals[]; };  // 3 planes
layout(std430, set = 0, binding = 6) readonly buffer Ink { float ink[]; };          // 3 planes
layout(std430, set = 0, binding = 7) readonly buffer Base { float base[]; };        // 4 planes
layout(std430, set = 0, binding = 8) writeonly buffer Color { float color[]; };     // 3 planes
layout(std430, set = 0, binding = 9) writeonly buffer Shade { float shade[]; };     // 3 planes
layout(std430, set = 0, binding = 10) writeonly buffer Ao { float ao_out[]; };
layout(std430, set = 0, binding = 11) writeonly buffer BaseOut { float base_out[]; };  // 4 planes
layout(push_constant) uniform Push {
    int width, height, use_envmap, flags;  // flags: 1 no shading, 2 no lines
    vec3 light;  // normalised
    float ambient;
    float ao_strength;
    float pad1, pad2, pad3;
} pc;

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int plane = pc.width * pc.height;
    const int i = y * pc.width + x;
    const vec4 style = table[labels[i]];
    const int mode = int(style.w);
    vec3 rgb = vec3(1.0), s = vec3(1.0);
    float ao = 1.0;
    if (mode != 0) {
        rgb = mode == 1 ? style.rgb : vec3(base[i], base[i + plane], base[i + 2 * plane]);
        const vec3 n = vec3(normals[i], normals[i + plane], normals[i + 2 * plane]);
        if ((pc.flags & 1) != 0) {
            // shade stays 1
        } else if (pc.use_envmap != 0) {
            const vec2 half_texel = 0.5 / vec2(textureSize(envmap, 0));
            const vec2 st = clamp(0.5 * (1.0 + n.xy), half_texel, 1.0 - half_texel);
            s = textureLod(envmap, st, 0.0).rgb;
        } else {
            s = vec3(pc.ambient + (1.0 - pc.ambient) * max(0.0, dot(n, pc.light)));
        }
        ao = 1.0 - pc.ao_strength * clamp(blurred[i] - depth[i], 0.0, 1.0);
    }
    base_out[i] = rgb.r;
    base_out[i + plane] = rgb.g;
    base_out[i + 2 * plane] = rgb.b;
    base_out[i + 3 * plane] = 1.0;
    const vec3 line = (pc.flags & 2) != 0 ? vec3(1.0) : vec3(ink[i], ink[i + plane], ink[i + 2 * plane]);
    const vec3 c = rgb * s * ao * line;
    color[i] = c.r;
    color[i + plane] = c.g;
    color[i + 2 * plane] = c.b;
    shade[i] = s.r;
    shade[i + plane] = s.g;
    shade[i + 2 * plane] = s.b;
    ao_out[i] = ao;
}
