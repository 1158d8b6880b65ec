#version 450
#extension GL_GOOGLE_include_directive : require
// Residual of the fp64 solution of iterative refinement (mixed precision), computed in fp64.
#define X_QUAD dvec4
#define ACC dvec4
#include "laplace_residual.glsl"
