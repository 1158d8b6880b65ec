// Shared by the Laplace solver kernels (engine/src/ops/laplace_gpu.cpp; kernels.hpp: LaplacePush,
// LaplaceState). Layout of a level of W x H cells: rows padded to a multiple of 4 cells (Q = ceil(W/4)
// "quads" per row), planes of Q*H quads, so the level kernels move 4 cells per vec4 load: llvmpipe runs
// every storage-buffer access with a per-lane address as a loop over the SIMD lanes, so the number of
// accesses, not bytes, sets the cost there (measured: a vec4 axpy 3x faster than the scalar one); on
// GPUs the 16-byte loads coalesce as well. Setup-time kernels use scalar views of the same buffers
// (cell (x, y) at y * 4Q + x).
//
// Per cell the coefficient buffer holds five planes: the weights of the edges to the left, right, up
// and down neighbours that are free cells of the same level (0 otherwise) and sink = the weight of its
// edges to Dirichlet pixels (>= 0; -1 marks a cell that is not free, padding included). The operator is
// (A x)_i = (wl + wr + wu + wd + sink) x_i - sum_k w_k x_k: the Galerkin form that aggregation
// coarsening preserves.
#extension GL_EXT_control_flow_attributes : require

#include "common.glsl"
#include "laplace_state.glsl"

// The level kernels' push constants (LaplacePush); the kernels that read or write full-frame images
// through a window declare LAPLACE_WINDOW_PUSH first and get LaplaceWindowPush instead.
#ifdef LAPLACE_WINDOW_PUSH
layout(push_constant) uniform Push {
    int width, height, channels, mode;
    int in_x0, in_y0, in_width, in_height;  // the level-0 box inside the full-frame images
} pc;
#else
layout(push_constant) uniform Push {
    int width, height, channels, mode;
    int coarse_width, coarse_height;
    float omega;
    int parity;
} pc;
#endif

const uint KIND_OUTSIDE = 0u, KIND_FREE = 1u, KIND_DIRICHLET = 2u;
const int LEFT = 0, RIGHT = 1, UP = 2, DOWN = 3, SINK = 4;  // coefficient planes

// Quads per invocation along x in the quad kernels (kLaplaceBlock in kernels.hpp), walked with a
// sliding window so each quad of x is loaded once per row.
const int BLOCK = 4;

int quads_per_row(int w) { return (w + 3) >> 2; }
int plane_quads(int w, int h) { return quads_per_row(w) * h; }
int plane_cells(int w, int h) { return 4 * plane_quads(w, h); }
int cell_index(int x, int y, int w) { return y * 4 * quads_per_row(w) + x; }

float diagonal(vec4 w, float sink) { return w.x + w.y + w.z + w.w + sink; }

// The quads of this invocation: row y, quads q0 .. q0 + BLOCK - 1 (clipped to the row).
int first_quad() { return int(gl_GlobalInvocationID.x) * BLOCK; }
