#version 450
#extension GL_GOOGLE_include_directive : require
// The Dirichlet values of the normal problem's silhouette pixels (normal_problem.comp's rim list), as
// normal_problem() computes them: the outward normal -grad(G * indicator), i.e. the normalised sum of
// g(dx) g(dy) (dx, dy) over the window's pixels q that are not "inside" as seen from the pixel's region
// (a different group and a level <= its own); pixels off the image count as inside. One lane per rim
// pixel, dispatched indirectly with the list's length (region_anchor.comp writes the command), so no
// lane walks a window for nothing. The sums are `precise` (no fused multiply-adds), so with correctly
// rounded sqrt and division (lavapipe) the values are the CPU's to the bit: nz = sqrt(1 - |n|^2) at a
// rim amplifies any difference there a thousandfold.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Keys { ivec2 keys[]; };
layout(std430, set = 0, binding = 1) readonly buffer Rim { uint rim[]; };
layout(std430, set = 0, binding = 2) buffer Values { float values[]; };  // 2 planes
layout(push_constant) uniform Push {
    int width, height, radius, pad;
    float gauss[16];  // g(d) for d = -radius .. radius (the CPU's values)
} pc;

const int MAX_RADIUS = 7;

void main()
{
    const uint id = gl_GlobalInvocationID.x;
    if (id >= rim[0]) return;
    const int w = pc.width, h = pc.height, i = int(rim[1 + id]);
    const int x = i % w, y = i / w;
    const ivec2 k = keys[i];
    precise float gx = 0.0, gy = 0.0;
    for (int dy = -pc.radius; dy <= pc.radius; ++dy)
        for (int dx = -pc.radius; dx <= pc.radius; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const ivec2 q = keys[qy * w + qx];
            if (q.x == k.x || q.y > k.y) continue;
            precise const float wgt = pc.gauss[dx + pc.radius] * pc.gauss[dy + pc.radius];
            gx += wgt * float(dx);
            gy += wgt * float(dy);
        }
    precise const float len = sqrt(gx * gx + gy * gy);
    values[i] = len > 1e-6 ? gx / len : 0.0;
    values[w * h + i] = len > 1e-6 ? gy / len : 0.0;
}
