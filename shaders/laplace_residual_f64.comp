#version 450
#extension GL_GOOGLE_include_directive : require
// Residual of an fp32 solution computed in fp64: the true residual, free of fp32 cancellation.
#define X_QUAD vec4
#define ACC dvec4
#include "laplace_residual.glsl"
