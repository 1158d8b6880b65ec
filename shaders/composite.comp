#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The composite pass of a rendered frame (render/composite.hpp): base colour x shading x ambient
// occlusion x line art; transparent labels stay paper. Four pixels per lane (planar4.glsl).
#include "common.glsl"
#include "planar4.glsl"

layout(set = 0, binding = 0) uniform sampler2D envmap;
layout(std430, set = 0, binding = 1) readonly buffer Labels { ivec4 labels[]; };
layout(std430, set = 0, binding = 2) readonly buffer Table { vec4 table[]; };  // rgb, mode
layout(std430, set = 0, binding = 3) readonly buffer Depth { vec4 depth[]; };
layout(std430, set = 0, binding = 4) readonly buffer Blurred { vec4 blurred[]; };
layout(std430, set = 0, binding = 5) readonly buffer Normals { vec4 normals[]; };  // 3 planes
layout(std430, set = 0, binding = 6) readonly buffer Ink { vec4 ink[]; };          // 3 planes
layout(std430, set = 0, binding = 7) readonly buffer Base { vec4 base[]; };        // 4 planes
layout(std430, set = 0, binding = 8) writeonly buffer Color { vec4 color[]; };     // 3 planes
layout(std430, set = 0, binding = 9) writeonly buffer Shade { vec4 shade[]; };     // 3 planes
layout(std430, set = 0, binding = 10) writeonly buffer Ao { vec4 ao_out[]; };
layout(std430, set = 0, binding = 11) writeonly buffer BaseOut { vec4 base_out[]; };  // 4 planes
layout(push_constant) uniform Push {
    int width, height, use_envmap, flags;  // flags: 1 no shading, 2 no lines
    vec3 light;  // normalised
    float ambient;
    float ao_strength;
    float pad1, pad2, pad3;
} pc;

PLANAR4_LOAD(ivec4, labels)
PLANAR4_LOAD(vec4, depth)
PLANAR4_LOAD(vec4, blurred)
PLANAR4_LOAD(vec4, normals)
PLANAR4_LOAD(vec4, ink)
PLANAR4_LOAD(vec4, base)
PLANAR4_STORE(vec4, color)
PLANAR4_STORE(vec4, shade)
PLANAR4_STORE(vec4, ao_out)
PLANAR4_STORE(vec4, base_out)

void main()
{
    const int plane = pc.width * pc.height;
    const int i = planar4_first(), n = planar4_count(i, plane);
    if (n <= 0) return;
    const ivec4 l = labels_load4(i, n);
    vec4 style[4];
    bool any_base = false, any_drawn = false;
    [[unroll]] for (int k = 0; k < 4; ++k) {
        style[k] = k < n ? table[l[k]] : vec4(0.0);
        any_base = any_base || int(style[k].w) == 2;
        any_drawn = any_drawn || int(style[k].w) != 0;
    }
    // Planes only a drawn (or textured) pixel needs are read only where the lane has one.
    vec4 b0 = vec4(1.0), b1 = vec4(1.0), b2 = vec4(1.0);
    if (any_base) b0 = base_load4(i, n), b1 = base_load4(i + plane, n), b2 = base_load4(i + 2 * plane, n);
    vec4 nx = vec4(0.0), ny = vec4(0.0), nz = vec4(0.0), ao = vec4(1.0);
    if (any_drawn) {
        nx = normals_load4(i, n), ny = normals_load4(i + plane, n), nz = normals_load4(i + 2 * plane, n);
        ao = 1.0 - pc.ao_strength * clamp(blurred_load4(i, n) - depth_load4(i, n), 0.0, 1.0);
    }
    vec4 r = vec4(1.0), g = vec4(1.0), bl = vec4(1.0), sr = vec4(1.0), sg = vec4(1.0), sb = vec4(1.0);
    [[unroll]] for (int k = 0; k < 4; ++k) {
        const int mode = int(style[k].w);
        if (mode == 0) {
            ao[k] = 1.0;
            continue;
        }
        const vec3 rgb = mode == 1 ? style[k].rgb : vec3(b0[k], b1[k], b2[k]);
        const vec3 nrm = vec3(nx[k], ny[k], nz[k]);
        vec3 s = vec3(1.0);
        if ((pc.flags & 1) != 0) {
            // shade stays 1
        } else if (pc.use_envmap != 0) {
            const vec2 half_texel = 0.5 / vec2(textureSize(envmap, 0));
            const vec2 st = clamp(0.5 * (1.0 + nrm.xy), half_texel, 1.0 - half_texel);
            s = textureLod(envmap, st, 0.0).rgb;
        } else {
            s = vec3(pc.ambient + (1.0 - pc.ambient) * max(0.0, dot(nrm, pc.light)));
        }
        r[k] = rgb.r, g[k] = rgb.g, bl[k] = rgb.b;
        sr[k] = s.r, sg[k] = s.g, sb[k] = s.b;
    }
    base_out_store4(i, n, r);
    base_out_store4(i + plane, n, g);
    base_out_store4(i + 2 * plane, n, bl);
    base_out_store4(i + 3 * plane, n, vec4(1.0));
    vec4 lr = vec4(1.0), lg = vec4(1.0), lb = vec4(1.0);
    if ((pc.flags & 2) == 0) lr = ink_load4(i, n), lg = ink_load4(i + plane, n), lb = ink_load4(i + 2 * plane, n);
    color_store4(i, n, r * sr * ao * lr);
    color_store4(i + plane, n, g * sg * ao * lg);
    color_store4(i + 2 * plane, n, bl * sb * ao * lb);
    shade_store4(i, n, sr);
    shade_store4(i + plane, n, sg);
    shade_store4(i + 2 * plane, n, sb);
    ao_out_store4(i, n, ao);
}
