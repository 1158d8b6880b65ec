#version 450
#extension GL_GOOGLE_include_directive : require
// Beier-Neely metamorphosis or an affine map drawn over a canvas (ops/morph.hpp; the CPU reference is
// engine/src/ops/morph_cpu.cpp, same operations in the same order). One lane per canvas pixel: its
// supersample^2 sub-pixel samples are mapped to the source, read bilinearly (transparent outside) and
// averaged; the average goes over the canvas (premultiplied RGBA, planar).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Source { float src[]; };     // 4 planes, premultiplied
layout(std430, set = 0, binding = 1) readonly buffer Lines { vec4 lines[]; };     // per pair: (P, Q), (P', Q')
layout(std430, set = 0, binding = 2) buffer Canvas { float canvas[]; };           // 4 planes, premultiplied
layout(push_constant) uniform Push {
    int width, height;      // canvas
    int src_width, src_height;
    int mode, pairs, supersample, pad0;  // mode 0 affine, 1 lines
    float source_scale, a, b, p;
    float perpendicular_scale, pad1, pad2, pad3;
    float m[6];             // affine: source = (m0 x + m1 y + m2, m3 x + m4 y + m5)
    float pad4, pad5;
} pc;

vec2 inverse_map(vec2 x)
{
    if (pc.mode == 0) return vec2(pc.m[0] * x.x + pc.m[1] * x.y + pc.m[2], pc.m[3] * x.x + pc.m[4] * x.y + pc.m[5]);
    vec2 sum = vec2(0.0);
    float wsum = 0.0;
    for (int k = 0; k < pc.pairs; ++k) {
        const vec4 s = lines[2 * k], t = lines[2 * k + 1];
        const vec2 d = t.zw - t.xy;
        const float len2 = d.x * d.x + d.y * d.y, len = sqrt(len2);
        const vec2 r = x - t.xy;
        const float u = (r.x * d.x + r.y * d.y) / len2;
        const float v = (r.x * -d.y + r.y * d.x) / len;
        const vec2 e = s.zw - s.xy;
        const float elen = sqrt(e.x * e.x + e.y * e.y);
        const float sv = pc.perpendicular_scale * v / elen;
        const vec2 xi = vec2(s.x + u * e.x - sv * e.y, s.y + u * e.y + sv * e.x);
        float dist;
        if (u < 0.0)
            dist = sqrt(r.x * r.x + r.y * r.y);
        else if (u > 1.0)
            dist = length(x - t.zw);
        else
            dist = abs(v);
        const float w = pow(pow(len, pc.p) / (pc.a + dist), pc.b);
        sum += w * (xi - x);
        wsum += w;
    }
    return x + sum / wsum;
}

float texel(int x, int y, int c)
{
    const bool inside = x >= 0 && y >= 0 && x < pc.src_width && y < pc.src_height;
    const int i = clamp(y, 0, pc.src_height - 1) * pc.src_width + clamp(x, 0, pc.src_width - 1);
    return inside ? src[i + c * pc.src_width * pc.src_height] : 0.0;
}

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int n = pc.supersample;
    const float inv_n = 1.0 / float(n), inv_count = 1.0 / float(n * n);
    vec4 acc = vec4(0.0);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const vec2 X = vec2(float(x) + (float(i) + 0.5) * inv_n, float(y) + (float(j) + 0.5) * inv_n);
            const vec2 s = inverse_map(X);
            const float tx = s.x * pc.source_scale - 0.5, ty = s.y * pc.source_scale - 0.5;
            if (!(tx > -1.0 && ty > -1.0 && tx < float(pc.src_width) && ty < float(pc.src_height))) continue;
            const float fx = floor(tx), fy = floor(ty);
            const int x0 = int(fx), y0 = int(fy);
            const float ax = tx - fx, ay = ty - fy;
            for (int c = 0; c < 4; ++c) {
                const float top = texel(x0, y0, c) * (1.0 - ax) + texel(x0 + 1, y0, c) * ax;
                const float bottom = texel(x0, y0 + 1, c) * (1.0 - ax) + texel(x0 + 1, y0 + 1, c) * ax;
                acc[c] += top * (1.0 - ay) + bottom * ay;
            }
        }
    const int plane = pc.width * pc.height, o = y * pc.width + x;
    const float alpha = acc.w * inv_count;
    for (int c = 0; c < 4; ++c) canvas[o + c * plane] = acc[c] * inv_count + (1.0 - alpha) * canvas[o + c * plane];
}
