#version 450
#extension GL_GOOGLE_include_directive : require
// A planar float image shown as 8-bit RGBA (ops/pack_rgba8.hpp; the CPU reference quantises the same
// way as the PNG writer): v' = v * scale + offset per channel, 1 channel as grey, 2 as (r, g, 0), 3-4
// as rgb; alpha 1. One lane per pixel.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(rgba8, set = 0, binding = 1) writeonly uniform image2D dst;
layout(push_constant) uniform Push {
    int width, height, channels, srgb;
    float scale, offset, pad1, pad2;
} pc;

// core/color_space.hpp's encoding (the CPU's std::pow may differ by an ulp: a rare byte of 1 at a rounding tie).
// NaN takes the linear toe and stays NaN (quantised to 0), as on the CPU.
float linear_to_srgb(float v) { return !(v > 0.0031308) ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055; }

// round(clamp(v) * 255) / 255: exact in the UNORM store.
float quantise(float v) { return v > 0.0 ? (v >= 1.0 ? 1.0 : floor(v * 255.0 + 0.5) / 255.0) : 0.0; }

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int plane = pc.width * pc.height;
    const int i = y * pc.width + x;
    vec3 v;
    if (pc.channels == 1) v = vec3(src[i]);
    else if (pc.channels == 2) v = vec3(src[i], src[i + plane], 0.0);
    else v = vec3(src[i], src[i + plane], src[i + 2 * plane]);
    v = v * pc.scale + pc.offset;
    if (pc.srgb != 0) v = vec3(linear_to_srgb(v.x), linear_to_srgb(v.y), linear_to_srgb(v.z));
    if (pc.channels == 2) v.z = 0.0;
    imageStore(dst, ivec2(x, y), vec4(quantise(v.x), quantise(v.y), quantise(v.z), 1.0));
}
