#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Edge weights of texture rounding (render/rounding.hpp rounding_weights, the CPU reference):
// h = scale * nz, w_ij = 1 / sqrt(1 + (h_i - h_j)^2) on the right / down edge when both pixels carry the
// same texture label, 0 otherwise. Four pixels per lane (planar4.glsl): the right neighbours are the
// lane's own but for the fifth pixel, the down neighbours the four one row below.
#include "common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { ivec4 labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };  // per label: shaded, textured
layout(std430, set = 0, binding = 2) readonly buffer Scale { vec4 scale[]; };  // strength * inradius
layout(std430, set = 0, binding = 3) readonly buffer Normals { vec4 normals[]; };  // 3 planes
layout(std430, set = 0, binding = 4) writeonly buffer Weights { vec4 weights[]; };  // right, down planes
layout(push_constant) uniform Push { int width, height, mode, pad; } pc;

PLANAR4_LOAD(ivec4, labels)
PLANAR4_LOAD(vec4, scale)
PLANAR4_LOAD(vec4, normals)
PLANAR4_STORE(vec4, weights)

// Heights of the n pixels from element i.
vec4 heights(int i, int n, int plane) { return scale_load4(i, n) * normals_load4(i + 2 * plane, n); }

void main()
{
    const int plane = pc.width * pc.height;
    const int i = planar4_first(), n = planar4_count(i, plane);
    if (n <= 0) return;
    const ivec4 l = labels_load4(i, n);
    bool any = false;
    [[unroll]] for (int k = 0; k < 4; ++k) any = any || (k < n && flags[l[k]].y != 0.0);
    vec4 right = vec4(0.0), down = vec4(0.0);
    if (any) {
        const vec4 h = heights(i, n, plane);
        // The pixel after the lane's last, and the four below (fewer on the last row).
        const int n5 = i + 4 < plane ? 1 : 0;
        const int l5 = n5 != 0 ? labels_load4(i + 4, 1).x : -1;
        const float h5 = n5 != 0 ? heights(i + 4, 1, plane).x : 0.0;
        const int nd = clamp(plane - (i + pc.width), 0, 4);
        const ivec4 ld = nd > 0 ? labels_load4(i + pc.width, nd) : ivec4(-1);
        const vec4 hd = nd > 0 ? heights(i + pc.width, nd, plane) : vec4(0.0);
        [[unroll]] for (int k = 0; k < 4; ++k) {
            if (k >= n || flags[l[k]].y == 0.0) continue;
            const int lr = k < 3 ? l[k + 1] : l5;
            const float hr = k < 3 ? h[k + 1] : h5;
            if ((i + k) % pc.width + 1 < pc.width && lr == l[k]) {
                const float d = h[k] - hr;
                right[k] = 1.0 / sqrt(1.0 + d * d);
            }
            if (k < nd && ld[k] == l[k]) {
                const float d = h[k] - hd[k];
                down[k] = 1.0 / sqrt(1.0 + d * d);
            }
        }
    }
    weights_store4(i, n, right);
    weights_store4(i + plane, n, down);
}
