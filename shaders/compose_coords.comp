#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The uv pass (render/rounding.hpp compose_coords, the CPU reference). In texture labels: the rounded
// position r (mode bit 0; else the pixel centre) looked up in the carried coordinates (mode bit 1;
// bilinear over the four pixels around r that carry the same label, weights renormalised, the pixel's
// own value when none does), or r itself without carried coordinates. Elsewhere the carried
// coordinates, or the pixel centre. Four pixels per lane (planar4.glsl).
#include "common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { ivec4 labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };  // per label: shaded, textured
layout(std430, set = 0, binding = 2) readonly buffer Rounded { vec4 rounded[]; };  // 2 planes
layout(std430, set = 0, binding = 3) readonly buffer Coords { vec4 coords[]; };    // 2 planes
layout(std430, set = 0, binding = 4) writeonly buffer Uv { vec4 uv[]; };           // 2 planes
layout(push_constant) uniform Push { int width, height, mode, pad; } pc;

PLANAR4_LOAD(ivec4, labels)
PLANAR4_LOAD(vec4, rounded)
PLANAR4_LOAD(vec4, coords)
PLANAR4_STORE(vec4, uv)

int label_at(int q) { return labels[q >> 2][q & 3]; }
vec2 carried(int q, int plane) { return vec2(coords[q >> 2][q & 3], coords[(q + plane) >> 2][(q + plane) & 3]); }

void main()
{
    const int plane = pc.width * pc.height;
    const int i = planar4_first(), n = planar4_count(i, plane);
    if (n <= 0) return;
    const bool has_rounded = (pc.mode & 1) != 0, has_coords = (pc.mode & 2) != 0;
    const ivec4 l = labels_load4(i, n);
    bool any = false;
    [[unroll]] for (int k = 0; k < 4; ++k) any = any || (k < n && flags[l[k]].y != 0.0);
    // The pixel centres, the carried coordinates and the rounded positions of the lane's pixels.
    vec4 cx, cy;
    [[unroll]] for (int k = 0; k < 4; ++k) {
        const int p = i + k;
        cx[k] = float(p % pc.width) + 0.5, cy[k] = float(p / pc.width) + 0.5;
    }
    vec4 u = cx, v = cy;
    if (has_coords) u = coords_load4(i, n), v = coords_load4(i + plane, n);
    if (any) {
        vec4 rx = cx, ry = cy;
        if (has_rounded) rx = rounded_load4(i, n), ry = rounded_load4(i + plane, n);
        [[unroll]] for (int k = 0; k < 4; ++k) {
            if (k >= n || flags[l[k]].y == 0.0) continue;
            vec2 out_uv = vec2(rx[k], ry[k]);
            if (has_coords) {
                const vec2 f = out_uv - 0.5;
                const ivec2 p0 = ivec2(floor(f));
                const vec2 a = f - vec2(p0);
                float sum = 0.0;
                vec2 acc = vec2(0.0);
                [[unroll]] for (int dy = 0; dy < 2; ++dy)
                    [[unroll]] for (int dx = 0; dx < 2; ++dx) {
                        const int qx = clamp(p0.x + dx, 0, pc.width - 1), qy = clamp(p0.y + dy, 0, pc.height - 1);
                        const int q = qy * pc.width + qx;
                        if (label_at(q) != l[k]) continue;
                        const float w = (dx != 0 ? a.x : 1.0 - a.x) * (dy != 0 ? a.y : 1.0 - a.y);
                        sum += w;
                        acc += w * carried(q, plane);
                    }
                out_uv = sum > 1e-6 ? acc / sum : vec2(u[k], v[k]);
            }
            u[k] = out_uv.x, v[k] = out_uv.y;
        }
    }
    uv_store4(i, n, u);
    uv_store4(i + plane, n, v);
}
