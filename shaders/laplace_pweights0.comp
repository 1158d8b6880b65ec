#version 450
#extension GL_GOOGLE_include_directive : require
// Prolongation weights from level 1 to level 0 (black-box multigrid, Dendy 1982): coarse cells sit at
// the even-even fine cells. A fine cell takes
//   even-even: the coarse cell there (injection);
//   odd-even:  its left and right coarse neighbours, weights a_L / (d - a_U - a_D), a_R / (...): the
//              stencil collapsed across the interpolation line, so a cut (w = 0) or a Dirichlet
//              neighbour (in d, not a coupling) lowers the weight instead of leaking through;
//   even-odd:  the same vertically;
//   odd-odd:   the harmonic mean of its four edge neighbours' interpolations, sum_k a_k P_k / d.
// a_k = w_k for free neighbours, 0 otherwise. PWeightsMode_edges writes the first three kinds (0 at
// odd-odd and cells that are not free), PWeightsMode_centres then the odd-odd cells. One invocation
// per padded cell (padding: 0).
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Coef { uint coef[]; };
layout(std430, set = 0, binding = 1) buffer P { uvec2 pw[]; };

// Couplings (left, right, up, down) to free neighbours and the diagonal d of the cell at (x, y), index i.
void couplings(int x, int y, int i, int pitch, out vec4 a, out float d)
{
    const uint word = coef[i];
    const vec2 own = edge_weights(word);
    const uint lw = x > 0 ? coef[i - 1] : 0u, uw = y > 0 ? coef[i - pitch] : 0u;
    const uint rw = x + 1 < pc.width ? coef[i + 1] : 0u, dw = y + 1 < pc.height ? coef[i + pitch] : 0u;
    const vec4 w = vec4(edge_weights(lw).x, own.x, edge_weights(uw).y, own.y);
    d = w.x + w.y + w.z + w.w;
    a = w * vec4(is_free(lw), is_free(rw), is_free(uw), is_free(dw));
}

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    const int pitch = 4 * quads_per_row(pc.width);
    if (x >= pitch || y >= pc.height) return;
    const int i = cell_index(x, y, pc.width);
    const bool odd_x = (x & 1) != 0, odd_y = (y & 1) != 0;
    if (pc.mode == PWeightsMode_centres && !(odd_x && odd_y)) return;
    vec4 w = vec4(0.0);
    if (x < pc.width && is_free(coef[i])) {
        vec4 a;
        float d;
        couplings(x, y, i, pitch, a, d);
        if (!odd_x && !odd_y) {
            w = vec4(1.0, 0.0, 0.0, 0.0);
        } else if (odd_x && !odd_y) {
            const float ac = d - a.z - a.w;
            if (ac > 1e-6 * d) w = vec4(a.x, a.y, 0.0, 0.0) / ac;
        } else if (!odd_x && odd_y) {
            const float ac = d - a.x - a.y;
            if (ac > 1e-6 * d) w = vec4(a.z, 0.0, a.w, 0.0) / ac;
        } else if (pc.mode == PWeightsMode_centres && d > 0.0) {
            // Left and up share this cell's base; right and down are one coarse cell over.
            const vec4 pl = x > 0 ? unpack_pweights(pw[i - 1]) : vec4(0.0);
            const vec4 pr = x + 1 < pc.width ? unpack_pweights(pw[i + 1]) : vec4(0.0);
            const vec4 pu = y > 0 ? unpack_pweights(pw[i - pitch]) : vec4(0.0);
            const vec4 pd = y + 1 < pc.height ? unpack_pweights(pw[i + pitch]) : vec4(0.0);
            w = vec4(a.x * pl.x + a.z * pu.x, a.y * pr.x + a.z * pu.y, a.x * pl.z + a.w * pd.x, a.y * pr.z + a.w * pd.y) / d;
        }
    }
    pw[i] = pack_pweights(w);
}
