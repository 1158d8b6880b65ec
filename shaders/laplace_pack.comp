#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Level 0 of the Laplace solver from the problem (ops/laplace.hpp) in full-frame images of
// in_width x in_height pixels; the level is the box of width x height pixels at (in_x0, in_y0).
// pc.mode (PackFlag bits):
//   coef:    the packed words (laplace_common.glsl): kinds and fp16 edge weights (unit_weights: all 1);
//   vectors: (kinds from the words when `coef` is not set) x = the initial guess at free cells (0
//            without `initial`), the Dirichlet value at Dirichlet cells, 0 elsewhere; g = -rhs at free
//            cells (`rhs`), else 0.
// One lane per padded quad of the level (padding: outside, 0), four cells per access on both sides
// (planar4.glsl): the level's rows are whole quads, and the aligned variant (in_width and in_x0
// multiples of 4, as the solver aligns the box) reads each input plane's four pixels as one vec4 and
// their kinds as one word.
#define LAPLACE_WINDOW_PUSH
#include "laplace_common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Kind { uint kind_words[]; };  // 4 kinds per word
layout(std430, set = 0, binding = 1) readonly buffer Weights { vec4 weights[]; };  // right, down planes
layout(std430, set = 0, binding = 2) readonly buffer Values { vec4 values[]; };
layout(std430, set = 0, binding = 3) readonly buffer Rhs { vec4 rhs[]; };
layout(std430, set = 0, binding = 4) readonly buffer Initial { vec4 initial[]; };
layout(std430, set = 0, binding = 5) buffer Coef { uvec4 coef[]; };  // read by the vectors pass
layout(std430, set = 0, binding = 6) writeonly buffer X { vec4 xvec[]; };
layout(std430, set = 0, binding = 7) writeonly buffer G { vec4 gvec[]; };

PLANAR4_LOAD(vec4, weights)
PLANAR4_LOAD(vec4, values)
PLANAR4_LOAD(vec4, rhs)
PLANAR4_LOAD(vec4, initial)

const uint KIND_OUTSIDE = 0u, KIND_FREE = 1u, KIND_DIRICHLET = 2u;
uint kind_at(int i) { return (kind_words[i >> 2] >> (8 * (i & 3))) & 0xffu; }
// The kinds of input pixels i .. i + n - 1 (outside past them).
uvec4 kinds4(int i, int n)
{
    uvec4 k = uvec4(KIND_OUTSIDE);
    if (PLANAR4_ALIGNED) {
        const uint w = kind_words[i >> 2];
        k = (uvec4(w) >> uvec4(0u, 8u, 16u, 24u)) & 0xffu;
        [[unroll]] for (int j = 0; j < 4; ++j)
            if (j >= n) k[j] = KIND_OUTSIDE;
    } else {
        [[unroll]] for (int j = 0; j < 4; ++j)
            if (j < n) k[j] = kind_at(i + j);
    }
    return k;
}

void main()
{
    const int qpr = quads_per_row(pc.width), lane = planar4_lane();
    if (lane >= qpr * pc.height) return;
    const int y = lane / qpr, x = 4 * (lane - y * qpr);
    const int nv = min(4, pc.width - x);             // the quad's cells inside the box (>= 1)
    const int n = pc.in_width * pc.in_height;        // input planes
    const int s = plane_cells(pc.width, pc.height);  // padded level planes
    const int pi = cell_index(x, y, pc.width);       // a multiple of 4
    const int i = (pc.in_y0 + y) * pc.in_width + pc.in_x0 + x;
    const bool unit = (pc.mode & PackFlag_unit_weights) != 0;
    uvec4 kind;
    if ((pc.mode & PackFlag_coef) == 0) {  // vectors only: the kinds packed earlier
        const uvec4 word = coef[pi >> 2];
        [[unroll]] for (int j = 0; j < 4; ++j)
            kind[j] = (word[j] & FREE_BIT) != 0u ? KIND_FREE : (word[j] & DIRICHLET_BIT) != 0u ? KIND_DIRICHLET : KIND_OUTSIDE;
    } else {
        kind = kinds4(i, nv);
        const uint after = x + 4 < pc.width ? kind_at(i + 4) : KIND_OUTSIDE;  // right of the quad's last cell
        const uvec4 below = y + 1 < pc.height ? kinds4(i + pc.in_width, nv) : uvec4(KIND_OUTSIDE);
        vec4 wr = vec4(1.0), wd = vec4(1.0);
        if (!unit) wr = weights_load4(i, nv), wd = weights_load4(n + i, nv);
        uvec4 word = uvec4(0u);
        [[unroll]] for (int j = 0; j < 4; ++j) {
            if (kind[j] == KIND_OUTSIDE) continue;
            const uint right_kind = j < 3 ? kind[j + 1] : after;
            const vec2 w = vec2(right_kind != KIND_OUTSIDE ? wr[j] : 0.0, below[j] != KIND_OUTSIDE ? wd[j] : 0.0);
            uint v = packHalf2x16(w) & WEIGHT_BITS;
            if (kind[j] == KIND_FREE) v |= FREE_BIT;
            if (kind[j] == KIND_DIRICHLET) v |= DIRICHLET_BIT;
            word[j] = v;
        }
        coef[pi >> 2] = word;
    }
    if ((pc.mode & PackFlag_vectors) != 0) {
        const bvec4 free_cell = equal(kind, uvec4(KIND_FREE)), dirichlet = equal(kind, uvec4(KIND_DIRICHLET));
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            vec4 v = mix(vec4(0.0), values_load4(c * n + i, nv), dirichlet);
            if ((pc.mode & PackFlag_initial) != 0) v = mix(v, initial_load4(c * n + i, nv), free_cell);
            xvec[(c * s + pi) >> 2] = v;
            if ((pc.mode & PackFlag_rhs) != 0) gvec[(c * s + pi) >> 2] = mix(vec4(0.0), -rhs_load4(c * n + i, nv), free_cell);
        }
    }
}
