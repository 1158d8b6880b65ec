#version 450
#extension GL_GOOGLE_include_directive : require
// LoG-negative mask: byte 1 where the response < -threshold, else 0; four pixels packed per uint, one
// uint per invocation (the plane is treated as a flat array, so no row bookkeeping).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Response { float response[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Mask { uint mask[]; };
layout(push_constant) uniform Push { int count; float threshold; int pad0; int pad1; } pc;

void main()
{
    const int i = int(gl_GlobalInvocationID.x);
    if (4 * i >= pc.count) return;
    uint bits = 0u;
    for (int k = 0; k < 4; ++k) {
        const int p = 4 * i + k;
        if (p < pc.count && response[p] < -pc.threshold) bits |= 1u << (8 * k);
    }
    mask[i] = bits;
}
