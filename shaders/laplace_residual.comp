#version 450
#extension GL_GOOGLE_include_directive : require
// Residual of an fp32 solution, computed in fp32 (devices without shaderFloat64).
#define X_TYPE float
#define ACC float
#include "laplace_residual.glsl"
