#version 450
#extension GL_GOOGLE_include_directive : require
// The uv pass (render/rounding.hpp compose_coords, the CPU reference). In texture labels: the rounded
// position r (mode bit 0; else the pixel centre) looked up in the carried coordinates (mode bit 1;
// bilinear over the four pixels around r that carry the same label, weights renormalised, the pixel's
// own value when none does), or r itself without carried coordinates. Elsewhere the carried
// coordinates, or the pixel centre. One lane per pixel; planar buffers.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { int labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };  // per label: shaded, textured
layout(std430, set = 0, binding = 2) readonly buffer Rounded { float rounded[]; };  // 2 planes
layout(std430, set = 0, binding = 3) readonly buffer Coords { float coords[]; };    // 2 planes
layout(std430, set = 0, binding = 4) writeonly buffer Uv { float uv[]; };           // 2 planes
layout(push_constant) uniform Push { int width, height, mode, pad; } pc;

vec2 carried(int i, int plane) { return vec2(coords[i], coords[i + plane]); }

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int plane = pc.width * pc.height;
    const int i = y * pc.width + x;
    const bool has_rounded = (pc.mode & 1) != 0, has_coords = (pc.mode & 2) != 0;
    const int l = labels[i];
    const vec2 centre = vec2(x, y) + 0.5;
    vec2 out_uv = has_coords ? carried(i, plane) : centre;
    if (flags[l].y != 0.0) {
        const vec2 r = has_rounded ? vec2(rounded[i], rounded[i + plane]) : centre;
        out_uv = r;
        if (has_coords) {
            const vec2 f = r - 0.5;
            const ivec2 p0 = ivec2(floor(f));
            const vec2 a = f - vec2(p0);
            float sum = 0.0;
            vec2 acc = vec2(0.0);
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const int qx = clamp(p0.x + dx, 0, pc.width - 1), qy = clamp(p0.y + dy, 0, pc.height - 1);
                    const int q = qy * pc.width + qx;
                    if (labels[q] != l) continue;
                    const float w = (dx != 0 ? a.x : 1.0 - a.x) * (dy != 0 ? a.y : 1.0 - a.y);
                    sum += w;
                    acc += w * carried(q, plane);
                }
            out_uv = sum > 1e-6 ? acc / sum : carried(i, plane);
        }
    }
    uv[i] = out_uv.x;
    uv[i + plane] = out_uv.y;
}
