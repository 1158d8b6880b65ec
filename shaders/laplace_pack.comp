#version 450
#extension GL_GOOGLE_include_directive : require
// Level 0 of the Laplace solver from the problem (ops/laplace.hpp) in full-frame images of
// in_width x in_height pixels; the level is the box of width x height pixels at (in_x0, in_y0).
// pc.mode (PackFlag bits):
//   coef:    the packed words (laplace_common.glsl): kinds and fp16 edge weights (unit_weights: all 1);
//   vectors: (kinds from the words when `coef` is not set) x = the initial guess at free cells (0 without `initial`), the Dirichlet value at Dirichlet
//            cells, 0 elsewhere; g = -rhs at free cells (`rhs`), else 0.
// One invocation per padded cell (padding: outside, 0).
#define LAPLACE_WINDOW_PUSH
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Kind { uint kind_words[]; };  // 4 kinds per word
layout(std430, set = 0, binding = 1) readonly buffer Weights { float weights[]; };  // right, down planes
layout(std430, set = 0, binding = 2) readonly buffer Values { float values[]; };
layout(std430, set = 0, binding = 3) readonly buffer Rhs { float rhs[]; };
layout(std430, set = 0, binding = 4) readonly buffer Initial { float initial[]; };
layout(std430, set = 0, binding = 5) buffer Coef { uint coef[]; };  // read by the vectors pass
layout(std430, set = 0, binding = 6) writeonly buffer X { float xvec[]; };
layout(std430, set = 0, binding = 7) writeonly buffer G { float gvec[]; };

const uint KIND_OUTSIDE = 0u, KIND_FREE = 1u, KIND_DIRICHLET = 2u;
uint kind_at(int i) { return (kind_words[i >> 2] >> (8 * (i & 3))) & 0xffu; }

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= 4 * quads_per_row(pc.width) || y >= pc.height) return;
    const int n = pc.in_width * pc.in_height;        // input planes
    const int s = plane_cells(pc.width, pc.height);  // padded level planes
    const int pi = cell_index(x, y, pc.width);
    const int i = (pc.in_y0 + y) * pc.in_width + pc.in_x0 + x;
    const bool unit = (pc.mode & PackFlag_unit_weights) != 0;
    uint kind;
    if ((pc.mode & PackFlag_coef) == 0) {  // vectors only: the kinds packed earlier
        const uint word = coef[pi];
        kind = (word & FREE_BIT) != 0u ? KIND_FREE : (word & DIRICHLET_BIT) != 0u ? KIND_DIRICHLET : KIND_OUTSIDE;
    } else {
        kind = x < pc.width ? kind_at(i) : KIND_OUTSIDE;
        uint word = 0u;
        if (kind != KIND_OUTSIDE) {
            const bool right = x + 1 < pc.width && kind_at(i + 1) != KIND_OUTSIDE;
            const bool down = y + 1 < pc.height && kind_at(i + pc.in_width) != KIND_OUTSIDE;
            const vec2 w = vec2(right ? (unit ? 1.0 : weights[i]) : 0.0, down ? (unit ? 1.0 : weights[n + i]) : 0.0);
            word = packHalf2x16(w) & WEIGHT_BITS;
            if (kind == KIND_FREE) word |= FREE_BIT;
            if (kind == KIND_DIRICHLET) word |= DIRICHLET_BIT;
        }
        coef[pi] = word;
    }
    if ((pc.mode & PackFlag_vectors) != 0) {
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            float v = 0.0, g = 0.0;
            if (kind == KIND_DIRICHLET) v = values[c * n + i];
            if (kind == KIND_FREE) {
                if ((pc.mode & PackFlag_initial) != 0) v = initial[c * n + i];
                if ((pc.mode & PackFlag_rhs) != 0) g = -rhs[c * n + i];
            }
            xvec[c * s + pi] = v;
            if ((pc.mode & PackFlag_rhs) != 0) gvec[c * s + pi] = g;
        }
    }
}
