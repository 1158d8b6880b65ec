#version 450
#extension GL_GOOGLE_include_directive : require
// laplace_pre9.glsl for up to 4 channels.
#define CHANNELS 4
#include "laplace_pre9.glsl"
