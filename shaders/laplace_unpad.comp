#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The level-0 solution (padded box layout) into a full-frame planar image of in_width x in_height
// pixels, the box at (in_x0, in_y0): free and Dirichlet pixels are written, outside pixels keep what the
// image holds (the caller's fallback). One lane per quad of the box (planar4.glsl): in the aligned
// variant (in_width and in_x0 multiples of 4) the image's four pixels are one vec4, read, merged and
// written back (no other lane touches them).
#define LAPLACE_WINDOW_PUSH
#include "laplace_common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uvec4 coef[]; };
layout(std430, set = 0, binding = 1) readonly buffer X { vec4 xvec[]; };
layout(std430, set = 0, binding = 2) buffer Out { vec4 outv[]; };

void main()
{
    const int qpr = quads_per_row(pc.width), lane = planar4_lane();
    if (lane >= qpr * pc.height) return;
    const int y = lane / qpr, x = 4 * (lane - y * qpr);
    const int nv = min(4, pc.width - x);
    const int pi = cell_index(x, y, pc.width);
    const uvec4 word = coef[pi >> 2];
    bvec4 on = notEqual(word & uvec4(FREE_BIT | DIRICHLET_BIT), uvec4(0u));
    [[unroll]] for (int j = 0; j < 4; ++j)
        if (j >= nv) on[j] = false;
    if (!any(on)) return;
    const int i = (pc.in_y0 + y) * pc.in_width + pc.in_x0 + x;
    const int n = pc.in_width * pc.in_height;
    const int s = plane_cells(pc.width, pc.height);
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const vec4 v = xvec[(c * s + pi) >> 2];
        const int e = c * n + i;
        if (PLANAR4_ALIGNED) {
            outv[e >> 2] = mix(outv[e >> 2], v, on);
        } else {
            [[unroll]] for (int j = 0; j < 4; ++j)
                if (on[j]) outv[(e + j) >> 2][(e + j) & 3] = v[j];
        }
    }
}
