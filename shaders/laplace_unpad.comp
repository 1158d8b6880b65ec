#version 450
#extension GL_GOOGLE_include_directive : require
// The level-0 solution (padded box layout) into a full-frame planar image of in_width x in_height
// pixels, the box at (in_x0, in_y0): free and Dirichlet pixels are written, outside pixels keep what the
// image holds (the caller's fallback). One invocation per pixel of the box.
#define LAPLACE_WINDOW_PUSH
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uint coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer X { float xvec[]; };
layout(std430, set = 0, binding = 2) buffer Out { float outv[]; };

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int pi = cell_index(x, y, pc.width);
    if ((coef[pi] & (FREE_BIT | DIRICHLET_BIT)) == 0u) return;
    const int i = (pc.in_y0 + y) * pc.in_width + pc.in_x0 + x;
    const int n = pc.in_width * pc.in_height;
    const int s = plane_cells(pc.width, pc.height);
    [[unroll]] for (int c = 0; c < 4; ++c)
        if (c < pc.channels) outv[c * n + i] = xvec[c * s + pi];
}
