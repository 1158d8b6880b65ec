#version 450
#extension GL_GOOGLE_include_directive : require
// Test kernel: samples a texture bilinearly at the pixel centres of a denser grid and writes the value
// both to a storage image and to a buffer, exercising sampled and storage image descriptors.
#include "common.glsl"

layout(set = 0, binding = 0) uniform sampler2D tex;
layout(set = 0, binding = 1, r32f) uniform writeonly image2D dst_image;
layout(std430, set = 0, binding = 2) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { int width; int height; int pad0; int pad1; } pc;

void main()
{
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= pc.width || p.y >= pc.height) return;
    const float v = texture(tex, (vec2(p) + 0.5) / vec2(pc.width, pc.height)).r;
    imageStore(dst_image, p, vec4(v));
    dst[p.y * pc.width + p.x] = v;
}
