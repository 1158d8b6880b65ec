#version 450
#extension GL_GOOGLE_include_directive : require
// Level-0 residual of fp32 arithmetic (the multigrid levels; devices without shaderFloat64).
#define X_QUAD vec4
#define ACC vec4
#include "laplace_residual0.glsl"
