#version 450
#extension GL_GOOGLE_include_directive : require
// laplace_pre0.glsl for up to 4 channels (registers hold a window of rows per channel).
#define CHANNELS 4
#include "laplace_pre0.glsl"
