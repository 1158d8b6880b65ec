#version 450
#extension GL_GOOGLE_include_directive : require
// laplace_post9.glsl for up to 4 channels.
#define CHANNELS 4
#include "laplace_post9.glsl"
