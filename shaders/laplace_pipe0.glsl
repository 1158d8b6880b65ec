// Level-0 kernels that run several red-black half-sweeps in one dispatch (laplace_pre0.comp,
// laplace_post0.comp, laplace_cg0.comp). A lane owns one quad of a row and walks down the rows of a
// segment, keeping a window of rows in registers: half-sweep k updates the row k rows behind the one
// just loaded, so every row goes through the half-sweeps in order with its neighbours above and below
// at the right stage (a wavefront), and neighbours along the row come from the adjacent lanes by
// subgroup shuffles. Nothing goes through shared memory, which llvmpipe runs as slowly as a
// storage-buffer gather; each value is loaded once per dispatch.
//
// The first and last lane of every subgroup are halo: they load their quads but write nothing, and a
// segment loads rows above and below its own. Their values go wrong one cell (one row) per half-sweep
// from the unknown side, so with at most 4 dependent half-sweeps (4 cells: one quad) the owned cells
// come out exactly as a sequential sweep would make them. Subgroups therefore step by S - 2 quads;
// workgroups hold 64 / S subgroups side by side and own pc.param2 rows each (even).
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_shuffle_relative : require

// The lane's quad and its role. pc.cwidth/cheight hold the coarse level's size; pc.param the segment
// rows (even); the caller dispatches ceil(nq / (quads per workgroup)) x ceil(height / rows) groups.
struct Lane {
    int q;        // quad index in the row (may be -1 or >= nq: a virtual quad of zeros)
    bool valid;   // a real quad
    bool core;    // writes its results
    int y0, y1;   // owned rows
    bool in_domain;  // the segment holds part of the domain (laplace_active.comp): else it skips its rows
};

// Per segment (subgroup x workgroup row), whether it holds part of the domain (laplace_active.comp).
layout(std430, set = 0, binding = 7) readonly buffer Active { uint active0[]; };

Lane lane_of(int nq, int rows)
{
    Lane l;
    const int lane = int(gl_SubgroupInvocationID), s = int(gl_SubgroupSize);
    const int subgroup = int(gl_WorkGroupID.x) * int(gl_NumSubgroups) + int(gl_SubgroupID);
    l.q = subgroup * (s - 2) + lane - 1;
    l.valid = l.q >= 0 && l.q < nq;
    l.core = l.valid && lane > 0 && lane < s - 1;
    l.y0 = int(gl_WorkGroupID.y) * rows;
    l.y1 = min(l.y0 + rows, pc.height);
    l.in_domain = active0[int(gl_WorkGroupID.y) * int(gl_NumWorkGroups.x * gl_NumSubgroups) + subgroup] != 0u;
    return l;
}

// The neighbour cells along the row of a quad's first and last cell, from the adjacent lanes.
float left_of(vec4 v) { return subgroupShuffleUp(v.w, 1); }
float right_of(vec4 v) { return subgroupShuffleDown(v.x, 1); }
uint left_word(uvec4 c) { return subgroupShuffleUp(c.w, 1); }

// The word left of a quad: the left lane's last one; the first lane, whose left neighbour belongs to no
// lane of the subgroup, loads it (so even the halo's diagonals are right: d is exact everywhere).
uint left_word_of(uvec4 cur, int row_start, Lane l, bool loaded)
{
    const uint shuffled = left_word(cur);
    if (gl_SubgroupInvocationID != 0u) return shuffled;
    return loaded && l.q > 0 && l.q - 1 < quads_per_row(pc.width) ? coef[row_start + l.q - 1].w : 0u;
}

// The stencil of a row's quad, computed once when the row is loaded (the half-sweeps reuse it): from
// its words, the down weights of the row above and the word on its left.
struct Row0 {
    vec4 wl, wr, wu, wd, d, inv_d;
    vec4 on;          // 1 at free cells (with edges)
    float free_left;  // 1 when the cell left of the quad is free
};

Row0 row0(uvec4 cur, vec4 up_down_weights, uint left)
{
    Row0 s;
    s.wr = right_weights(cur);
    s.wd = down_weights(cur);
    s.wl = vec4(edge_weights(left).x, s.wr.xyz);
    s.wu = up_down_weights;
    s.d = s.wl + s.wr + s.wu + s.wd;
    s.on = free_mask(cur) * vec4(greaterThan(s.d, vec4(0.0)));
    s.inv_d = s.on / max(s.d, vec4(1e-30));
    s.free_left = is_free(left) ? 1.0 : 0.0;
    return s;
}

Row0 empty_row0()
{
    Row0 s;
    s.wl = s.wr = s.wu = s.wd = s.d = s.inv_d = s.on = vec4(0.0);
    s.free_left = 0.0;
    return s;
}

// sum_k w_k v_k with the row neighbours from the adjacent lanes.
vec4 neighbours0(Row0 s, vec4 cur, vec4 up, vec4 down)
{
    return s.wl * vec4(left_of(cur), cur.xyz) + s.wr * vec4(cur.yzw, right_of(cur)) + s.wu * up + s.wd * down;
}

// The components of a quad in row y that have colour `colour` (0 red: (x + y) even).
vec4 colour_mask(int y, int colour) { return ((y + colour) & 1) == 0 ? vec4(1.0, 0.0, 1.0, 0.0) : vec4(0.0, 1.0, 0.0, 1.0); }

// Prolongation weights computed where they are needed instead of read (laplace_pweights0.comp's
// formulas and fp16 rounding, so they equal what the Galerkin setup used). A row's edge weights need
// the rows above and below (their free cells); `pa`, `pb` per cell are: even-even (1, 0), odd-even the
// left and right coarse neighbours, even-odd the upper and lower ones, odd-odd 0 (see centre_weights).
float fp16(float v) { return unpackHalf2x16(packHalf2x16(vec2(v, 0.0))).x; }

struct Couplings {
    vec4 l, r, u, d;  // a_k = w_k for free neighbours
};

Couplings couplings0(Row0 s, Row0 up, Row0 down)
{
    Couplings a;
    a.l = s.wl * vec4(s.free_left, s.on.xyz);
    a.r = s.wr * vec4(s.on.yzw, subgroupShuffleDown(s.on.x, 1));
    a.u = s.wu * up.on;
    a.d = s.wd * down.on;
    return a;
}

void edge_weights0(Row0 s, Row0 up, Row0 down, int y, out vec4 pa, out vec4 pb)
{
    const Couplings a = couplings0(s, up, down);
    pa = vec4(0.0);
    pb = vec4(0.0);
    [[unroll]] for (int j = 0; j < 4; ++j) {
        if (s.on[j] == 0.0) continue;
        const bool odd_x = (j & 1) != 0, odd_y = (y & 1) != 0;
        if (!odd_x && !odd_y) {
            pa[j] = 1.0;
        } else if (odd_x && !odd_y) {
            const float ac = s.d[j] - a.u[j] - a.d[j];
            if (ac > 1e-6 * s.d[j]) pa[j] = fp16(a.l[j] / ac), pb[j] = fp16(a.r[j] / ac);
        } else if (!odd_x && odd_y) {
            const float ac = s.d[j] - a.l[j] - a.r[j];
            if (ac > 1e-6 * s.d[j]) pa[j] = fp16(a.u[j] / ac), pb[j] = fp16(a.d[j] / ac);
        }
    }
}

// The four cells' weights (to base, base + x, base + y, base + xy) of row y from its edge weights
// (pa, pb) and those of the rows above and below.
void cell_weights0(Row0 s, Row0 up, Row0 down, int y, vec4 pa, vec4 pb, vec4 pa_up, vec4 pb_up, vec4 pa_down,
                   vec4 pb_down, out vec4 w[4])
{
    const Couplings a = couplings0(s, up, down);
    const float pa_right = subgroupShuffleDown(pa.x, 1), pb_right = subgroupShuffleDown(pb.x, 1);
    [[unroll]] for (int j = 0; j < 4; ++j) {
        const bool odd_x = (j & 1) != 0, odd_y = (y & 1) != 0;
        if (!odd_x && !odd_y) {
            w[j] = vec4(pa[j], 0.0, 0.0, 0.0);
        } else if (odd_x && !odd_y) {
            w[j] = vec4(pa[j], pb[j], 0.0, 0.0);
        } else if (!odd_x && odd_y) {
            w[j] = vec4(pa[j], 0.0, pb[j], 0.0);
        } else if (s.on[j] != 0.0 && s.d[j] > 0.0) {
            // Left and up share this cell's base; right and down are one coarse cell over.
            const float l0 = pa[j - 1], ly = pb[j - 1];
            const float r0 = j == 3 ? pa_right : pa[j + 1], ry = j == 3 ? pb_right : pb[j + 1];
            const vec4 v = vec4(a.l[j] * l0 + a.u[j] * pa_up[j], a.r[j] * r0 + a.u[j] * pb_up[j],
                                a.l[j] * ly + a.d[j] * pa_down[j], a.r[j] * ry + a.d[j] * pb_down[j]) /
                           s.d[j];
            w[j] = vec4(fp16(v.x), fp16(v.y), fp16(v.z), fp16(v.w));
        } else {
            w[j] = vec4(0.0);
        }
    }
}
