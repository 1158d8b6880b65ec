#version 450
#extension GL_GOOGLE_include_directive : require
// Level-0 residual of the fp64 solution of mixed-precision refinement, in fp64.
#define X_QUAD dvec4
#define ACC dvec4
#include "laplace_residual0.glsl"
