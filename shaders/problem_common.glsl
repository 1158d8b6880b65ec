// Shared by the kernels that build the render's Laplace problems on the device (render/problems_gpu.hpp).
// The kinds are bytes (ops::PixelKind), four per 32-bit word in pixel order, so an invocation owns
// the four consecutive pixels of one word (which may span two rows); the dispatch folds those
// invocations into a 2D grid of groups_x groups per row.
#include "common.glsl"

layout(push_constant) uniform Push {
    int width, height, groups_x, mode;
    float strength, pad0, pad1, pad2;
} pc;

const uint KIND_OUTSIDE = 0u, KIND_FREE = 1u, KIND_DIRICHLET = 2u;

// The word (first pixel 4 * word) of this invocation; -1 past the frame.
int word_index()
{
    const int id = int(gl_GlobalInvocationID.y) * pc.groups_x * int(gl_WorkGroupSize.x) + int(gl_GlobalInvocationID.x);
    return 4 * id < pc.width * pc.height ? id : -1;
}
