// The level-0 five-point stencil on a quad (laplace_common.glsl), for kernels that walk a row a quad
// at a time. Before including, declare `readonly buffer Coef { uvec4 coef[]; }`.
// Out-of-grid neighbours have weight 0, so any in-bounds filler value is fine.

struct Stencil0 {
    vec4 wl, wr, wu, wd;  // edge weights to the left, right, up and down neighbours
    vec4 d;               // wl + wr + wu + wd
    vec4 on;              // 1 at free cells
};

// `left` is the quad before q in the row (its last cell's right weight is this quad's first left
// weight); row is y * nq.
Stencil0 stencil0(uvec4 cur, uvec4 left, int q, int y, int nq)
{
    Stencil0 s;
    s.wr = right_weights(cur);
    s.wd = down_weights(cur);
    s.wl = vec4(q > 0 ? edge_weights(left.w).x : 0.0, s.wr.xyz);
    s.wu = y > 0 ? down_weights(coef[(y - 1) * nq + q]) : vec4(0.0);
    s.d = s.wl + s.wr + s.wu + s.wd;
    s.on = free_mask(cur);
    return s;
}

// sum_k w_k v_k for the quad `cur` with its row neighbours `prev` and `next` and the quads above and below.
vec4 neighbour_sum(Stencil0 s, vec4 prev, vec4 cur, vec4 next, vec4 up, vec4 down)
{
    return s.wl * vec4(prev.w, cur.xyz) + s.wr * vec4(cur.yzw, next.x) + s.wu * up + s.wd * down;
}
