// The Laplace solver's kernels (shaders/laplace_*.comp), declared beside the operator that owns them:
// push-constant structs bound to their declarations, the integer modes shared with the shaders
// (shaders/laplace_modes.glsl) and the layout constants the shaders also define.
#pragma once

#include <cstdint>

#include "celkit/gpu/kernel.hpp"
#include "celkit/gpu/planar4.hpp"
#include "laplace_modes.glsl"

namespace celkit::ops::laplace {

#define CELKIT_LAPLACE_ENUM_VALUE(type, name, value) name = value,
enum class PackFlag : std::int32_t { LAPLACE_PACK_FLAGS(CELKIT_LAPLACE_ENUM_VALUE) };
enum class PWeightsMode : std::int32_t { LAPLACE_PWEIGHTS_MODES(CELKIT_LAPLACE_ENUM_VALUE) };
enum class ScalarsMode : std::int32_t { LAPLACE_SCALARS_MODES(CELKIT_LAPLACE_ENUM_VALUE) };
enum class VectorMode : std::int32_t { LAPLACE_VECTOR_MODES(CELKIT_LAPLACE_ENUM_VALUE) };
enum class ResidualMode : std::int32_t { LAPLACE_RESIDUAL_MODES(CELKIT_LAPLACE_ENUM_VALUE) };
#undef CELKIT_LAPLACE_ENUM_VALUE

// The grid kernels' push constants (laplace_common.glsl): this level, the next coarser one, and a
// per-kernel int (colour, flags) and float (damping).
struct GridPush {
    std::int32_t width, height, channels, mode;
    std::int32_t cwidth, cheight;
    std::int32_t param;
    float fparam;
};
static_assert(sizeof(GridPush) == 32);

// laplace_pack and laplace_unpad: the level-0 box (width x height) at (in_x0, in_y0) in full-frame
// images of in_width x in_height pixels.
struct WindowPush {
    std::int32_t width, height, channels, mode;
    std::int32_t in_x0, in_y0, in_width, in_height;
};
static_assert(sizeof(WindowPush) == 32);

struct ScalarsPush {
    std::int32_t mode, groups, channels, max_iterations;
    float tol2, floor2;
    std::int32_t shapes, pad1;  // shapes: indirect dispatch commands (laplace_scalars.comp)
};
static_assert(sizeof(ScalarsPush) == 32);

// Mirrors shaders/laplace_state.glsl (std430).
struct State {
    float rz[4], alpha[4], beta[4], rr[4], rr0[4], cnorm[4], threshold[4];
    std::uint32_t running[4], counters[4];
};
static_assert(sizeof(State) == 144);

// Quads (4 cells of a row) per invocation of the quad kernels (BLOCK in laplace_common.glsl).
inline constexpr std::uint32_t kBlock = 4;
// Largest coarsest level the one-workgroup dense solve takes (MAX_CELLS in laplace_coarse.comp).
inline constexpr int kCoarseCells = 64;

template <typename Push>
using Kernel = gpu::TypedKernel<Push>;

// One lane per quad of the box, aligned where in_width and in_x0 are multiples of 4 (gpu/planar4.hpp).
extern const gpu::Planar4Kernel<WindowPush> pack;  // kind, weights, values, rhs, initial -> coef, x, g
extern const Kernel<GridPush> active;     // coef or a9 -> per segment of a level: holds part of the domain
extern const Kernel<GridPush> pweights0;           // coef -> pw (level 0 -> 1 prolongation weights)
extern const Kernel<GridPush> pweights9;           // a9 -> pw
extern const Kernel<GridPush> galerkin0;           // coef, pw -> a9 of level 1
extern const Kernel<GridPush> galerkin9;           // a9, pw -> a9 of the next level
extern const Kernel<GridPush> coarse_solve;        // a9, factor, b -> x (mode 0 factor, 1 solve; one workgroup)
// Level-0 V-cycle halves and conjugate-gradient step, several half-sweeps per dispatch
// (laplace_pipe0.glsl); _c4 for 3-4 channels. 64 lanes per workgroup, split into subgroups.
extern const Kernel<GridPush> pre0, pre0_c4;    // coef, state, r in, p, r out, z, coarse b, active0
extern const Kernel<GridPush> post0, post0_c4;  // coef, r, z pre, pw, coarse x, z, partials, active0
extern const Kernel<GridPush> cg0, cg0_c4;      // coef, state, z, p in, p out, e, partials, active0
// Coarse-level V-cycle halves, two four-colour sweeps per dispatch (laplace_pipe9.glsl).
extern const Kernel<GridPush> pre9, pre9_c4;    // a9, b, x pre, pw, next b, active
extern const Kernel<GridPush> post9, post9_c4;  // a9, b, x pre, pw, next x, x, active
inline constexpr std::uint32_t kPipeLanes = 64;
// Pipe kernel modes (bits of GridPush::mode; param = rows per workgroup, even).
inline constexpr std::int32_t kPipeFold = 2;        // pre0: r -= alpha A p first
inline constexpr std::int32_t kPipeFirst = 2;       // cg0: the first direction p = z
extern const Kernel<GridPush> residual0;            // coef, g, x -> r, partials (fp32)
extern const Kernel<GridPush> residual0_f64;        // same, fp64 arithmetic
extern const Kernel<GridPush> residual0_x64;        // same, fp64 x
extern const Kernel<GridPush> update;               // state, a, b, e
extern const Kernel<GridPush> refine;               // e, x, x64
extern const Kernel<ScalarsPush> scalars;           // partials, state, indirect args (one workgroup)
extern const Kernel<GridPush> jacobi0;              // coef, g, x in -> x out
extern const gpu::Planar4Kernel<WindowPush> unpad;  // coef, x -> full-frame solution (as pack)

}  // namespace celkit::ops::laplace
