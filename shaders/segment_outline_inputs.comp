#version 450
#extension GL_GOOGLE_include_directive : require
// Outline inputs of segmentation (segment/outline.hpp): sharpened S = I + R and the packed LoG-negative
// mask (R < -threshold, one byte per pixel, four per uint) for `count` pixels starting at element
// `first` of the band images I and R (their rows past the halo). One invocation per four pixels, word
// i = y * stride + x of a 2-D grid (a 1-D one would exceed the workgroup-count limit on large bands).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Intensity { float intensity[]; };
layout(std430, set = 0, binding = 1) readonly buffer Response { float response[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Sharpened { float sharpened[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Mask { uint mask[]; };
layout(push_constant) uniform Push { int first; int count; float threshold; int stride; } pc;

void main()
{
    if (int(gl_GlobalInvocationID.x) >= pc.stride) return;
    const int i = int(gl_GlobalInvocationID.y) * pc.stride + int(gl_GlobalInvocationID.x);
    if (4 * i >= pc.count) return;
    uint bits = 0u;
    for (int k = 0; k < 4; ++k) {
        const int p = 4 * i + k;
        if (p >= pc.count) break;
        const float r = response[pc.first + p];
        sharpened[p] = intensity[pc.first + p] + r;
        if (r < -pc.threshold) bits |= 1u << (8 * k);
    }
    mask[i] = bits;
}
