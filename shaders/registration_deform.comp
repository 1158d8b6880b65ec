#version 450
#extension GL_GOOGLE_include_directive : require
// The dense deformation, one lane per pixel (dense_deformation / Lattice::map of track/registration.hpp):
// for a mask pixel the position of its centre, bilinear in its cell's corners; NaN elsewhere. Output 2
// planes (x, y) of the source's size.
#include "registration.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Mask { uint mask[]; };  // bytes, packed 4 per word
layout(std430, set = 0, binding = 1) readonly buffer Grid { int cell_of_grid[]; };
layout(std430, set = 0, binding = 2) readonly buffer CornerId { int corner_id[]; };  // (cells_x + 1) per row
layout(std430, set = 0, binding = 3) readonly buffer Pos { vec2 pos[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Deformation { float deformation[]; };

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || y >= pc.height) return;
    const int i = y * pc.width + x, plane = pc.width * pc.height;
    const float nan = uintBitsToFloat(0x7fc00000u);
    vec2 q = vec2(nan);
    if (((mask[i >> 2] >> (8 * (i & 3))) & 0xffu) != 0u) {
        precise float fx = (float(x) + 0.5 - float(pc.x0)) / float(pc.cell);
        precise float fy = (float(y) + 0.5 - float(pc.y0)) / float(pc.cell);
        if (fx >= 0.0 && fy >= 0.0) {
            const int ci = int(fx), cj = int(fy);
            if (ci < pc.cells_x && cj < pc.cells_y && cell_of_grid[cj * pc.cells_x + ci] >= 0) {
                const int row = pc.cells_x + 1;
                const vec2 a = pos[corner_id[cj * row + ci]], b = pos[corner_id[cj * row + ci + 1]];
                const vec2 c = pos[corner_id[(cj + 1) * row + ci]], d = pos[corner_id[(cj + 1) * row + ci + 1]];
                q = patch_point(a, b, c, d, vec2(fx - float(ci), fy - float(cj)));
            }
        }
    }
    deformation[i] = q.x;
    deformation[i + plane] = q.y;
}
