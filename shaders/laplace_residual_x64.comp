#version 450
#extension GL_GOOGLE_include_directive : require
// Residual of the fp64 solution of iterative refinement (mixed precision), computed in fp64.
#define X_TYPE double
#define ACC double
#include "laplace_residual.glsl"
