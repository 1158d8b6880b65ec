// Quad stencil helpers for the level kernels. Before including, declare
//   layout(...) readonly buffer Coef { vec4 coef[]; };   // five planes (laplace_common.glsl)
// Neighbour quads along x come from a window of three quads (previous, current, next); rows above and
// below are loaded. Out-of-grid neighbours have weight 0, so any in-bounds filler is fine.

struct QuadCoef {
    vec4 wl, wr, wu, wd, sink;
};

QuadCoef load_coef(int qi, int plane)
{
    QuadCoef k;
    k.wl = coef[LEFT * plane + qi];
    k.wr = coef[RIGHT * plane + qi];
    k.wu = coef[UP * plane + qi];
    k.wd = coef[DOWN * plane + qi];
    k.sink = coef[SINK * plane + qi];
    return k;
}

vec4 quad_diagonal(QuadCoef k) { return k.wl + k.wr + k.wu + k.wd + max(k.sink, vec4(0.0)); }

// sum_k w_k x_k for the four cells of a quad.
vec4 neighbour_sum(QuadCoef k, vec4 prev, vec4 cur, vec4 next, vec4 up, vec4 down)
{
    return k.wl * vec4(prev.w, cur.xyz) + k.wr * vec4(cur.yzw, next.x) + k.wu * up + k.wd * down;
}
