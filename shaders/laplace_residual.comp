#version 450
#extension GL_GOOGLE_include_directive : require
// Residual of an fp32 solution in fp32: the multigrid levels, and devices without shaderFloat64.
#define X_QUAD vec4
#define ACC vec4
#include "laplace_residual.glsl"
