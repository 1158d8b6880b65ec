// The integer modes of the Laplace solver's kernels, shared by the shaders and the C++ side
// (engine/src/ops/laplace_kernels.hpp), so the two can never disagree. Each list is
// X(type, name, value): C++ turns it into `enum class type { name = value }`, GLSL into constants
// `type_name`. Plain preprocessor text: valid GLSL and C++.
#ifndef CELKIT_LAPLACE_MODES_GLSL
#define CELKIT_LAPLACE_MODES_GLSL

// Four-colour Gauss-Seidel sweeps per smoothing of a coarse level (laplace_pipe9.glsl); the sweeps
// set the pipe kernels' halo (one quad and four rows per sweep).
#define LAPLACE_COARSE_SWEEPS 2

// laplace_pack.comp: what to write (bits).
#define LAPLACE_PACK_FLAGS(X) \
    X(PackFlag, coef, 1)      \
    X(PackFlag, vectors, 2)   \
    X(PackFlag, rhs, 4)       \
    X(PackFlag, initial, 8)   \
    X(PackFlag, unit_weights, 16)

// laplace_pweights*.comp: edge and injection points first, then centre points (which use the edges').
#define LAPLACE_PWEIGHTS_MODES(X) \
    X(PWeightsMode, edges, 0)     \
    X(PWeightsMode, centres, 1)

// laplace_scalars.comp: the conjugate-gradient scalars on the state buffer (see there).
#define LAPLACE_SCALARS_MODES(X) \
    X(ScalarsMode, cnorm, 0)     \
    X(ScalarsMode, rr0, 1)       \
    X(ScalarsMode, init, 2)      \
    X(ScalarsMode, alpha, 3)     \
    X(ScalarsMode, beta, 4)

// laplace_update.comp and laplace_refine.comp: vector updates on level 0.
//   cg_finish: e += alpha p (the last step); add: x += e;
//   x64_copy: x64 = x; x64_add: x64 += e; x64_round: x = x64;
//   cg_finish_either: e += alpha p, p being a or b by the conjugate-gradient steps the device ran (a
//   solve recorded whole for one submit, whose host cannot know where its iteration stopped).
#define LAPLACE_VECTOR_MODES(X) \
    X(VectorMode, cg_finish, 0) \
    X(VectorMode, add, 1)       \
    X(VectorMode, x64_copy, 2)  \
    X(VectorMode, x64_add, 3)   \
    X(VectorMode, x64_round, 4) \
    X(VectorMode, cg_finish_either, 5)

// laplace_residual0*.comp: r = g - A x with the partial sums of r.r (true), or without (multigrid).
#define LAPLACE_RESIDUAL_MODES(X) \
    X(ResidualMode, plain, 0)     \
    X(ResidualMode, with_norm, 1)

#ifndef __cplusplus
#define LAPLACE_GLSL_CONST(type, name, value) const int type##_##name = value;
LAPLACE_PACK_FLAGS(LAPLACE_GLSL_CONST)
LAPLACE_PWEIGHTS_MODES(LAPLACE_GLSL_CONST)
LAPLACE_SCALARS_MODES(LAPLACE_GLSL_CONST)
LAPLACE_VECTOR_MODES(LAPLACE_GLSL_CONST)
LAPLACE_RESIDUAL_MODES(LAPLACE_GLSL_CONST)
#endif

#endif
