#version 450
#extension GL_GOOGLE_include_directive : require
// x_fine += P x_coarse: each fine cell adds its coarse base cells' values times its prolongation
// weights (laplace_pweights*.comp; 0 at cells that are not free or active). One invocation per cell.
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer P { uvec2 pw[]; };
layout(std430, set = 0, binding = 1) readonly buffer XC { float xc[]; };
layout(std430, set = 0, binding = 2) buffer XF { float xf[]; };

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int fs = plane_cells(pc.width, pc.height), cs = plane_cells(pc.cwidth, pc.cheight);
    const int fi = cell_index(x, y, pc.width);
    const vec4 w = unpack_pweights(pw[fi]);
    if (w == vec4(0.0)) return;
    const int bx = x >> 1, by = y >> 1;
    const bool right = bx + 1 < pc.cwidth, below = by + 1 < pc.cheight;
    const int c0 = cell_index(bx, by, pc.cwidth);
    const int cw = 4 * quads_per_row(pc.cwidth);
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        const int o = c * cs + c0;
        float v = w.x * xc[o];
        if (right) v += w.y * xc[o + 1];
        if (below) v += w.z * xc[o + cw];
        if (right && below) v += w.w * xc[o + cw + 1];
        xf[c * fs + fi] += v;
    }
}
