#version 450
#extension GL_GOOGLE_include_directive : require
// Level 0 of the Laplace solver from the problem (ops/laplace.hpp, unpadded inputs) into the padded
// level layout. Inputs are images of in_width x in_height pixels; the level is the box of width x height
// pixels at (in_x0, in_y0) in them (the whole image when the host cropped them to the box). Per cell: per free pixel the weights of its edges to free neighbours, the weight to Dirichlet
// neighbours (sink), the right-hand side c = -b + sum over Dirichlet neighbours of w * value, and the
// initial guess. Non-free pixels and padding get sink = -1, c = 0 and x = their Dirichlet value (0
// elsewhere), so x is the full solution image. One invocation per padded cell.
#define LAPLACE_WINDOW_PUSH
#include "laplace_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Kind { uint kind_words[]; };  // 4 kinds per word
layout(std430, set = 0, binding = 1) readonly buffer Weights { float weights[]; };  // right, down planes
layout(std430, set = 0, binding = 2) readonly buffer Values { float values[]; };
layout(std430, set = 0, binding = 3) readonly buffer Rhs { float rhs[]; };
layout(std430, set = 0, binding = 4) readonly buffer Initial { float initial[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Coef { float coef[]; };
layout(std430, set = 0, binding = 6) writeonly buffer C { float cvec[]; };
layout(std430, set = 0, binding = 7) writeonly buffer X { float xvec[]; };

// pc.mode bit 0: rhs given, bit 1: initial guess given.
uint kind_at(int i) { return (kind_words[i >> 2] >> (8 * (i & 3))) & 0xffu; }

void main()
{
    const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= 4 * quads_per_row(pc.width) || y >= pc.height) return;
    const int n = pc.in_width * pc.in_height;       // input planes
    const int s = plane_cells(pc.width, pc.height);  // padded level planes
    const int pi = cell_index(x, y, pc.width);
    const int i = (pc.in_y0 + y) * pc.in_width + pc.in_x0 + x;
    const uint kind = x < pc.width ? kind_at(i) : KIND_OUTSIDE;
    if (kind != KIND_FREE) {
        for (int k = 0; k < 4; ++k) coef[k * s + pi] = 0.0;
        coef[SINK * s + pi] = -1.0;
        [[unroll]] for (int c = 0; c < 4; ++c) {
            if (c >= pc.channels) break;
            cvec[c * s + pi] = 0.0;
            xvec[c * s + pi] = kind == KIND_DIRICHLET ? values[c * n + i] : 0.0;
        }
        return;
    }
    // Left, right, up, down: neighbour index, whether it exists, and the weight of the edge.
    const int nb[4] = int[4](i - 1, i + 1, i - pc.in_width, i + pc.in_width);
    const bool exists[4] = bool[4](x > 0, x + 1 < pc.width, y > 0, y + 1 < pc.height);
    float w[4] = float[4](0.0, 0.0, 0.0, 0.0);
    float sink = 0.0;
    float acc[4] = float[4](0.0, 0.0, 0.0, 0.0);
    [[unroll]] for (int d = 0; d < 4; ++d) {
        if (!exists[d]) continue;
        const int j = nb[d];
        const uint kj = kind_at(j);
        if (kj == KIND_OUTSIDE) continue;
        const float weight = d == 0 ? weights[j] : d == 1 ? weights[i] : d == 2 ? weights[n + j] : weights[n + i];
        if (kj == KIND_FREE) {
            w[d] = weight;
        } else {
            sink += weight;
            [[unroll]] for (int c = 0; c < 4; ++c)
                if (c < pc.channels) acc[c] += weight * values[c * n + j];
        }
    }
    for (int k = 0; k < 4; ++k) coef[k * s + pi] = w[k];
    coef[SINK * s + pi] = sink;
    [[unroll]] for (int c = 0; c < 4; ++c) {
        if (c >= pc.channels) break;
        cvec[c * s + pi] = acc[c] - ((pc.mode & 1) != 0 ? rhs[c * n + i] : 0.0);
        xvec[c * s + pi] = (pc.mode & 2) != 0 ? initial[c * n + i] : 0.0;
    }
}
