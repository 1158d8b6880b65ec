#version 450
#extension GL_GOOGLE_include_directive : require
// Signed distance from the two transforms: on feature pixels -(distance to the complement) and the
// nearest non-feature pixel, elsewhere the distance to the features (written in place).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Features { uint feature_words[]; };
layout(std430, set = 0, binding = 1) readonly buffer InDist { float in_dist[]; };
layout(std430, set = 0, binding = 2) readonly buffer InNear { float in_near[]; };
layout(std430, set = 0, binding = 3) buffer Dist { float dist[]; };
layout(std430, set = 0, binding = 4) buffer Nearest { float nearest[]; };
layout(push_constant) uniform Push { int width, height, with_nearest, pad; } pc;

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int n = pc.width * pc.height, i = y * pc.width + x;
    if (((feature_words[i >> 2] >> (8 * (i & 3))) & 0xffu) == 0u) return;
    dist[i] = -in_dist[i];
    if (pc.with_nearest != 0) {
        nearest[i] = in_near[i];
        nearest[n + i] = in_near[n + i];
    }
}
