#version 450
#extension GL_GOOGLE_include_directive : require
// Exact EDT, pass 1 (Felzenszwalb & Huttenlocher): per column, the row of the nearest feature pixel in
// that column (-1: none), by a downward and an upward sweep. One invocation per column.
// pc.invert = 1 transforms the complement (the inside of a signed transform).
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Features { uint feature_words[]; };  // 4 bytes per word
layout(std430, set = 0, binding = 1) buffer Near { int near_row[]; };
layout(push_constant) uniform Push { int width, height, invert, pad; } pc;

bool is_feature(int i) { return (((feature_words[i >> 2] >> (8 * (i & 3))) & 0xffu) != 0u) != (pc.invert != 0); }

void main()
{
    const int x = int(gl_GlobalInvocationID.x);
    if (x >= pc.width) return;
    int last = -1;
    for (int y = 0; y < pc.height; ++y) {
        const int i = y * pc.width + x;
        if (is_feature(i)) last = y;
        near_row[i] = last;
    }
    int next = -1;
    for (int y = pc.height - 1; y >= 0; --y) {
        const int i = y * pc.width + x;
        if (is_feature(i)) next = y;
        const int above = near_row[i];
        if (next >= 0 && (above < 0 || next - y < y - above)) near_row[i] = next;
    }
}
