#version 450
#extension GL_GOOGLE_include_directive : require
// laplace_post9.glsl for up to 2 channels.
#define CHANNELS 2
#include "laplace_post9.glsl"
