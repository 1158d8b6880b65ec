// Shared by the Laplace solver kernels (engine/src/ops/laplace_gpu.cpp, kernels.hpp: LaplacePush,
// LaplaceState). A level of the multigrid hierarchy stores, per cell, vec4 w4 = the weights of the
// edges to its left, right, up and down neighbours that are free cells of the same level (0 otherwise)
// and float sink = the weight of its edges to Dirichlet pixels (>= 0; -1 marks a cell that is not
// free). The operator is (A x)_i = (sum(w4) + sink) x_i - sum_k w4_k x_k: the Galerkin form that
// aggregation coarsening preserves exactly.
#extension GL_EXT_control_flow_attributes : require

#include "common.glsl"

layout(push_constant) uniform Push {
    int width, height, channels, mode;
    int coarse_width, coarse_height;
    float omega;
    int parity;
} pc;

// Cells per invocation along x in the level kernels (kLaplaceBlock in kernels.hpp).
const int BLOCK = 8;

// The cells of an invocation: x = block_first() + k * block_stride(), k < BLOCK. At each step the
// workgroup's lanes along x take consecutive cells, so a SIMD row of lanes loads contiguous memory.
int block_first() { return int(gl_WorkGroupID.x * gl_WorkGroupSize.x) * BLOCK + int(gl_LocalInvocationID.x); }
int block_stride() { return int(gl_WorkGroupSize.x); }

const uint KIND_OUTSIDE = 0u, KIND_FREE = 1u, KIND_DIRICHLET = 2u;

#include "laplace_state.glsl"

float diagonal(vec4 w, float sink) { return w.x + w.y + w.z + w.w + sink; }

// Neighbour indices clamped into the grid: edges leaving the grid have weight 0, so the clamped read
// only has to be in bounds.
ivec4 neighbours(int x, int y, int w, int h)
{
    const int i = y * w + x;
    return ivec4(x > 0 ? i - 1 : i, x + 1 < w ? i + 1 : i, y > 0 ? i - w : i, y + 1 < h ? i + w : i);
}
