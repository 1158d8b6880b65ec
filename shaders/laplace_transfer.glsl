// Restriction and prolongation inside the pipe kernels (laplace_pre*.glsl, laplace_post*.glsl). A lane's
// quad q of fine row y (cells 4q .. 4q + 3) reaches the coarse cells 2q, 2q + 1, 2q + 2 of coarse rows
// y >> 1 and (y >> 1) + 1; w0 .. w3 are its cells' weights towards their base, base + x, base + y and
// base + xy (laplace_pweights*.comp). Before including: CHANNELS, Lane (q, core, y0, y1), and
// LAPLACE_RESTRICTION with `writeonly buffer BC { float bc[]; }` or LAPLACE_PROLONGATION with
// `readonly buffer XC { vec4 xc[]; }` (coarse quads; padding 0) and `readonly buffer P { uvec4 pw[]; }`.

#ifdef LAPLACE_RESTRICTION
// The sums for coarse rows (y >> 1) and (y >> 1) + 1 of the last fine row added, per channel.
vec3 acc_a[CHANNELS], acc_b[CHANNELS];

void restriction_begin()
{
    [[unroll]] for (int c = 0; c < CHANNELS; ++c) acc_a[c] = acc_b[c] = vec3(0.0);
}

void restrict_quad(int c, vec4 res, vec4 w0, vec4 w1, vec4 w2, vec4 w3)
{
    acc_a[c] += vec3(w0.x * res.x + w1.x * res.y, w0.y * res.x + w1.y * res.y + w2.x * res.z + w3.x * res.w,
                     w2.y * res.z + w3.y * res.w);
    acc_b[c] += vec3(w0.z * res.x + w1.z * res.y, w0.w * res.x + w1.w * res.y + w2.z * res.z + w3.z * res.w,
                     w2.w * res.z + w3.w * res.w);
}

// Coarse row j is complete: lane q writes its cells 2q (with the left lane's share of it) and 2q + 1
// when it owns the row (2j in its rows); then the next coarse row's sums move up.
void emit_coarse_row(int j, Lane l)
{
    const int cs = plane_cells(pc.cwidth, pc.cheight);
    const bool owned = l.core && 2 * j >= l.y0 && 2 * j < l.y1 && j < pc.cheight;
    [[unroll]] for (int c = 0; c < CHANNELS; ++c) {
        if (c >= pc.channels) break;
        const float from_left = subgroupShuffleUp(acc_a[c].z, 1);
        const int x0 = 2 * l.q;
        if (owned) {
            if (x0 < pc.cwidth) bc[c * cs + cell_index(x0, j, pc.cwidth)] = acc_a[c].x + from_left;
            if (x0 + 1 < pc.cwidth) bc[c * cs + cell_index(x0 + 1, j, pc.cwidth)] = acc_a[c].y;
        }
    }
    [[unroll]] for (int c = 0; c < CHANNELS; ++c) acc_a[c] = acc_b[c], acc_b[c] = vec3(0.0);
}
#endif

#ifdef LAPLACE_PROLONGATION
// The coarse values quad q of fine row y interpolates from in coarse row cy: cells 2q, 2q + 1, 2q + 2,
// from the coarse quad q / 2 this lane loads and the next one, which the right lane loads.
vec3 coarse3(int c, int q, int cy, bool valid)
{
    const int cq = quads_per_row(pc.cwidth);
    const bool ok = valid && cy < pc.cheight && (q >> 1) < cq;
    const vec4 v = ok ? xc[c * plane_quads(pc.cwidth, pc.cheight) + cy * cq + (q >> 1)] : vec4(0.0);
    const float next = subgroupShuffleDown(v.x, 1);
    return (q & 1) == 0 ? v.xyz : vec3(v.zw, next);
}

// Quad o's cells' weights w0 .. w3 from `readonly buffer P { uvec4 pw[]; }` (two cells per uvec4);
// zero where !ok.
void quad_pweights(int o, bool ok, out vec4 w0, out vec4 w1, out vec4 w2, out vec4 w3)
{
    w0 = w1 = w2 = w3 = vec4(0.0);
    if (ok) {
        const uvec4 p01 = pw[2 * o], p23 = pw[2 * o + 1];
        w0 = unpack_pweights(p01.xy), w1 = unpack_pweights(p01.zw);
        w2 = unpack_pweights(p23.xy), w3 = unpack_pweights(p23.zw);
    }
}

// P x_coarse on quad q of fine row y, channel c (call in uniform control flow: it shuffles).
vec4 prolong_quad(int c, int q, int y, bool valid, vec4 w0, vec4 w1, vec4 w2, vec4 w3)
{
    const vec3 a = coarse3(c, q, y >> 1, valid), b = coarse3(c, q, (y >> 1) + 1, valid);
    return vec4(dot(w0, vec4(a.x, a.y, b.x, b.y)), dot(w1, vec4(a.x, a.y, b.x, b.y)), dot(w2, vec4(a.y, a.z, b.y, b.z)),
                dot(w3, vec4(a.y, a.z, b.y, b.z)));
}
#endif
