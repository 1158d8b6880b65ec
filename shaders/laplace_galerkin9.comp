#version 450
#extension GL_GOOGLE_include_directive : require
// The next coarser nine-point operator from a coarse level's (laplace_galerkin.glsl).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer A { float a[]; };

const int FINE_PLANE_C = 0;  // laplace_stencil9.glsl's order: C, E, S, SE, SW

// Entry of cell (x, y) towards (x + dx, y + dy) in the stored symmetric form.
float fine_entry(int x, int y, int dx, int dy)
{
    const int s = plane_cells(pc.width, pc.height);
    const int i = cell_index(x, y, pc.width);
    if (dy == 0) {
        if (dx == 0) return a[i];
        return dx == 1 ? a[1 * s + i] : a[1 * s + i - 1];                  // E, or W = E of x - 1
    }
    const int pitch = 4 * quads_per_row(pc.width);
    if (dy == 1) return dx == 0 ? a[2 * s + i] : dx == 1 ? a[3 * s + i] : a[4 * s + i];  // S, SE, SW
    // dy == -1: N = S of the row above, NW = SE of (x - 1, y - 1), NE = SW of (x + 1, y - 1)
    return dx == 0 ? a[2 * s + i - pitch] : dx == -1 ? a[3 * s + i - pitch - 1] : a[4 * s + i - pitch + 1];
}
#define FINE_ENTRY(x, y, dx, dy) fine_entry(x, y, dx, dy)

#include "laplace_galerkin.glsl"
