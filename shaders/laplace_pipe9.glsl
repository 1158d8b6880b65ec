// Coarse-level kernels with two sweeps of four-colour Gauss-Seidel in one dispatch (laplace_pre9.glsl,
// laplace_post9.glsl), built like the level-0 ones (laplace_pipe0.glsl): a lane owns a quad and walks
// down the rows with a window of them in registers, stage k of the sweeps updating the row k behind
// the one just loaded; row neighbours come by subgroup shuffles. A colour's cells all lie on rows of
// one parity, so a stage changes nothing its vertical neighbours read at that stage, and the wavefront
// reproduces the sequential sweeps exactly.
//
// Two sweeps spread wrong values from an unknown side up to 8 cells along a row (a colour chain can
// travel several cells per sweep; counted for both sides and both orders) but only 4 rows, so a
// subgroup has two halo quads on each side (it steps by S - 4 quads, needs S >= 8) and a workgroup
// loads 8 rows above and below the ones it owns.
// Before including, declare `readonly buffer A { vec4 a9[]; }` (laplace_stencil9.glsl's five planes)
// and define LAPLACE_ACTIVE_BINDING.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_shuffle_relative : require

const int STAGES = 4 * LAPLACE_COARSE_SWEEPS, HALO_QUADS = LAPLACE_COARSE_SWEEPS, HALO_ROWS = 4 * LAPLACE_COARSE_SWEEPS;

struct Lane {
    int q;
    bool valid, core;
    int y0, y1;
    bool in_domain;  // the segment holds part of the domain (laplace_active.comp): else it skips its rows
};

// Per segment (subgroup x workgroup row), whether it holds part of the domain; the including kernel
// defines LAPLACE_ACTIVE_BINDING, its binding.
layout(std430, set = 0, binding = LAPLACE_ACTIVE_BINDING) readonly buffer Active { uint active9[]; };

Lane lane_of(int nq, int rows)
{
    Lane l;
    const int lane = int(gl_SubgroupInvocationID), s = int(gl_SubgroupSize);
    const int subgroup = int(gl_WorkGroupID.x) * int(gl_NumSubgroups) + int(gl_SubgroupID);
    l.q = subgroup * (s - 2 * HALO_QUADS) + lane - HALO_QUADS;
    l.valid = l.q >= 0 && l.q < nq;
    l.core = l.valid && lane >= HALO_QUADS && lane < s - HALO_QUADS;
    l.y0 = int(gl_WorkGroupID.y) * rows;
    l.y1 = min(l.y0 + rows, pc.height);
    l.in_domain = active9[int(gl_WorkGroupID.y) * int(gl_NumWorkGroups.x * gl_NumSubgroups) + subgroup] != 0u;
    return l;
}

// A row's nine-point stencil for its quad (the off-diagonal entries), 1 / C and the active cells.
struct Row9 {
    vec4 c, w, e, n, s, nw, ne, sw, se;
    vec4 inv_c, on;  // s, se, sw are the next row's N, NW, NE
};

Row9 empty_row9()
{
    Row9 r;
    r.c = r.w = r.e = r.n = r.s = r.nw = r.ne = r.sw = r.se = r.inv_c = r.on = vec4(0.0);
    return r;
}

// Loads row y's entries (zeros for a row that is not loaded); `up` is the row above's.
Row9 load_row9(int q, int y, bool loaded, int nq, int plane, Row9 up)
{
    const int o = y * nq + q;
    Row9 r;
    r.c = loaded ? a9[A_C * plane + o] : vec4(0.0);
    const vec4 c = r.c;
    r.e = loaded ? a9[A_E * plane + o] : vec4(0.0);
    r.s = loaded ? a9[A_S * plane + o] : vec4(0.0);
    r.se = loaded ? a9[A_SE * plane + o] : vec4(0.0);
    r.sw = loaded ? a9[A_SW * plane + o] : vec4(0.0);
    r.w = vec4(subgroupShuffleUp(r.e.w, 1), r.e.xyz);
    r.n = up.s;
    r.nw = vec4(subgroupShuffleUp(up.se.w, 1), up.se.xyz);
    r.ne = vec4(up.sw.yzw, subgroupShuffleDown(up.sw.x, 1));
    r.on = vec4(greaterThan(c, vec4(0.0)));
    r.inv_c = r.on / max(c, vec4(1e-30));
    return r;
}

// sum_k a_k v_k over the eight neighbours; `up`, `cur`, `down` are this lane's quads of the three rows.
vec4 neighbours9(Row9 k, vec4 up, vec4 cur, vec4 down)
{
    return k.w * vec4(subgroupShuffleUp(cur.w, 1), cur.xyz) + k.e * vec4(cur.yzw, subgroupShuffleDown(cur.x, 1)) +
           k.n * up + k.s * down + k.nw * vec4(subgroupShuffleUp(up.w, 1), up.xyz) +
           k.ne * vec4(up.yzw, subgroupShuffleDown(up.x, 1)) + k.sw * vec4(subgroupShuffleUp(down.w, 1), down.xyz) +
           k.se * vec4(down.yzw, subgroupShuffleDown(down.x, 1));
}

// The cells of colour c = (x & 1) + 2 (y & 1) in a quad of row y.
bvec4 colour9(int y, int c)
{
    if ((y & 1) != (c >> 1)) return bvec4(false);
    return (c & 1) == 0 ? bvec4(true, false, true, false) : bvec4(false, true, false, true);
}
