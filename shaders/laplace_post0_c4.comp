#version 450
#extension GL_GOOGLE_include_directive : require
// laplace_post0.glsl for up to 4 channels (registers hold a window of rows per channel).
#define CHANNELS 4
#include "laplace_post0.glsl"
