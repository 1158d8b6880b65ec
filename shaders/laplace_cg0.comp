#version 450
#extension GL_GOOGLE_include_directive : require
// laplace_cg0.glsl for up to 2 channels (registers hold a window of rows per channel).
#define CHANNELS 2
#include "laplace_cg0.glsl"
