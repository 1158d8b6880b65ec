#version 450
#extension GL_GOOGLE_include_directive : require
// Level-0 residual of an fp32 solution in fp64 arithmetic (the true residual, free of fp32 cancellation).
#define X_QUAD vec4
#define ACC dvec4
#include "laplace_residual0.glsl"
