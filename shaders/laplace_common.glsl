// Shared by the Laplace solver's kernels (engine/src/ops/laplace_gpu*.cpp, declared in
// engine/src/ops/laplace_kernels.cpp). A level of W x H cells stores its rows padded to whole quads of
// 4 cells (Q = ceil(W / 4) quads per row) and every per-cell quantity as planes of Q * H quads, so the
// level kernels move 4 cells per vec4 access (llvmpipe pays per access, GPUs coalesce 16-byte loads);
// setup kernels and the restriction use scalar views of the same buffers (cell (x, y) at y * 4Q + x).
//
// Level 0 packs a cell into one 32-bit word (laplace_pack.comp): the fp16 weights of the edges to the
// right and down neighbours in bits 0-14 and 16-30 (0 where the edge does not exist: a neighbour
// outside or beyond the box), bit 15 set for a free cell, bit 31 for a Dirichlet cell. Its operator is
// (A v)_i = d_i v_i - sum_k w_k v_k over the 4 neighbours, d_i the sum of the cell's 4 edge weights;
// vectors hold 0 at cells that are not free (corrections) or the Dirichlet values there (the solution),
// so the same stencil gives the residual of both. Coarse levels hold a symmetric 9-point Galerkin
// operator as five planes of signed matrix entries (laplace_stencil9.glsl).
#extension GL_EXT_control_flow_attributes : require

#include "common.glsl"
#include "laplace_modes.glsl"

#ifdef LAPLACE_WINDOW_PUSH
// Kernels between full-frame images and the level-0 box (pack, unpad).
layout(push_constant) uniform Push {
    int width, height, channels, mode;      // the box
    int in_x0, in_y0, in_width, in_height;  // the box inside the full-frame images
} pc;
#else
layout(push_constant) uniform Push {
    int width, height, channels, mode;  // this level
    int cwidth, cheight;                // the next coarser level
    int param;                          // per kernel: colour, flags
    float fparam;                       // per kernel: damping
} pc;
#endif

// Quads per invocation along x in the quad kernels (kLaplaceBlock in laplace_kernels.hpp).
const int BLOCK = 4;

int quads_per_row(int w) { return (w + 3) >> 2; }
int plane_quads(int w, int h) { return quads_per_row(w) * h; }
int plane_cells(int w, int h) { return 4 * plane_quads(w, h); }
int cell_index(int x, int y, int w) { return y * 4 * quads_per_row(w) + x; }
int first_quad() { return int(gl_GlobalInvocationID.x) * BLOCK; }

// Level-0 words.
const uint FREE_BIT = 0x8000u, DIRICHLET_BIT = 0x80000000u, WEIGHT_BITS = 0x7fff7fffu;
vec2 edge_weights(uint word) { return unpackHalf2x16(word & WEIGHT_BITS); }  // (right, down)
bool is_free(uint word) { return (word & FREE_BIT) != 0u; }
vec4 right_weights(uvec4 c)
{
    return vec4(edge_weights(c.x).x, edge_weights(c.y).x, edge_weights(c.z).x, edge_weights(c.w).x);
}
vec4 down_weights(uvec4 c)
{
    return vec4(edge_weights(c.x).y, edge_weights(c.y).y, edge_weights(c.z).y, edge_weights(c.w).y);
}
vec4 free_mask(uvec4 c) { return vec4(notEqual(c & uvec4(FREE_BIT), uvec4(0u))); }

// Prolongation weights of a fine cell (laplace_pweights*.comp): to the coarse cells at its base
// (x >> 1, y >> 1) and the base + (1, 0), (0, 1), (1, 1), as two packHalf2x16 words.
vec4 unpack_pweights(uvec2 p) { return vec4(unpackHalf2x16(p.x), unpackHalf2x16(p.y)); }
uvec2 pack_pweights(vec4 w) { return uvec2(packHalf2x16(w.xy), packHalf2x16(w.zw)); }
