#version 450
#extension GL_GOOGLE_include_directive : require
// Exact EDT, pass 2 (Felzenszwalb & Huttenlocher): per row, the lower envelope of the parabolas
// (x - q)^2 + g(q)^2 of the columns q that have a feature (g = distance to it from pass 1), then the
// squared distance of every pixel of the row. Squared distances are integers (exact up to 2^31); the
// envelope's intersection abscissae are floats, so near-ties are settled by also trying the next
// parabola. One invocation per row; `v`, `z` are its slices of the scratch buffers.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Near { int near_row[]; };
layout(std430, set = 0, binding = 1) buffer V { int v[]; };    // W per row: parabola apexes
layout(std430, set = 0, binding = 2) buffer Z { float z[]; };  // W + 1 per row: boundaries
layout(std430, set = 0, binding = 3) writeonly buffer Dist { float dist[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Nearest { float nearest[]; };  // x plane, y plane
layout(push_constant) uniform Push { int width, height, with_nearest, pad; } pc;

int g2(int q, int y)  // squared vertical distance in column q (the row has a feature there)
{
    const int d = near_row[y * pc.width + q] - y;
    return d * d;
}

void main()
{
    const int y = int(gl_GlobalInvocationID.x);
    if (y >= pc.height) return;
    const int n = pc.width * pc.height;
    const int vb = y * pc.width, zb = y * (pc.width + 1);
    const float inf = uintBitsToFloat(0x7f800000u);
    int k = -1;
    for (int q = 0; q < pc.width; ++q) {
        if (near_row[y * pc.width + q] < 0) continue;
        const int fq = g2(q, y) + q * q;
        float s = 0.0;
        while (k >= 0) {
            const int p = v[vb + k];
            s = float(fq - (g2(p, y) + p * p)) / float(2 * (q - p));
            if (s > z[zb + k]) break;
            --k;
        }
        ++k;
        v[vb + k] = q;
        z[zb + k] = k == 0 ? -inf : s;
        z[zb + k + 1] = inf;
    }
    int j = 0;
    for (int x = 0; x < pc.width; ++x) {
        const int i = y * pc.width + x;
        if (k < 0) {  // no feature in any column of this row's reach: the whole image has none
            dist[i] = inf;
            if (pc.with_nearest != 0) {
                nearest[i] = -1.0;
                nearest[n + i] = -1.0;
            }
            continue;
        }
        while (z[zb + j + 1] < float(x)) ++j;
        int q = v[vb + j];
        int d2 = (x - q) * (x - q) + g2(q, y);
        if (j < k) {
            const int q1 = v[vb + j + 1];
            const int d21 = (x - q1) * (x - q1) + g2(q1, y);
            if (d21 < d2) {
                q = q1;
                d2 = d21;
            }
        }
        dist[i] = sqrt(float(d2));
        if (pc.with_nearest != 0) {
            nearest[i] = float(q);
            nearest[n + i] = float(near_row[y * pc.width + q]);
        }
    }
}
