#version 450
#extension GL_GOOGLE_include_directive : require
// Level 1's nine-point operator from level 0's five-point one (laplace_galerkin.glsl).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uint coef[]; };

// Level-0 matrix entry of cell (x, y) towards (x + dx, y + dy): d on the diagonal, -w towards a free
// neighbour, 0 otherwise (no coupling: Dirichlet and outside neighbours are not unknowns).
float fine_entry(int x, int y, int dx, int dy)
{
    if (dx != 0 && dy != 0) return 0.0;
    const int pitch = 4 * quads_per_row(pc.width), i = cell_index(x, y, pc.width);
    const uint word = coef[i];
    if (!is_free(word)) return 0.0;
    if (dx == 0 && dy == 0) {
        const vec2 own = edge_weights(word);
        const float wl = x > 0 ? edge_weights(coef[i - 1]).x : 0.0, wu = y > 0 ? edge_weights(coef[i - pitch]).y : 0.0;
        return own.x + own.y + wl + wu;
    }
    const int j = i + dx + dy * pitch;
    if (!is_free(coef[j])) return 0.0;
    return -(dx == 1 ? edge_weights(word).x : dx == -1 ? edge_weights(coef[j]).x : dy == 1 ? edge_weights(word).y : edge_weights(coef[j]).y);
}
#define FINE_ENTRY(x, y, dx, dy) fine_entry(x, y, dx, dy)

#include "laplace_galerkin.glsl"
