#version 450
#extension GL_GOOGLE_include_directive : require
// Edge weights of texture rounding (render/rounding.hpp rounding_weights, the CPU reference):
// h = scale * nz, w_ij = 1 / sqrt(1 + (h_i - h_j)^2) on the right / down edge when both pixels carry the
// same texture label, 0 otherwise. One lane per pixel; planar buffers.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { int labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };  // per label: shaded, textured
layout(std430, set = 0, binding = 2) readonly buffer Scale { float scale[]; };  // strength * inradius
layout(std430, set = 0, binding = 3) readonly buffer Normals { float normals[]; };  // 3 planes
layout(std430, set = 0, binding = 4) writeonly buffer Weights { float weights[]; };  // right, down planes
layout(push_constant) uniform Push { int width, height, mode, pad; } pc;

float height_at(int i, int plane) { return scale[i] * normals[i + 2 * plane]; }

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int plane = pc.width * pc.height;
    const int i = y * pc.width + x;
    const int l = labels[i];
    float right = 0.0, down = 0.0;
    if (flags[l].y != 0.0) {
        const float h = height_at(i, plane);
        if (x + 1 < pc.width && labels[i + 1] == l) {
            const float d = h - height_at(i + 1, plane);
            right = 1.0 / sqrt(1.0 + d * d);
        }
        if (y + 1 < pc.height && labels[i + pc.width] == l) {
            const float d = h - height_at(i + pc.width, plane);
            down = 1.0 / sqrt(1.0 + d * d);
        }
    }
    weights[i] = right;
    weights[i + plane] = down;
}
