#version 450
#extension GL_GOOGLE_include_directive : require
// dst = src, 16 bytes per invocation: the device's copy bandwidth as a compute kernel sees it, the
// yardstick `celkit bench laplace` compares the solver's full-resolution passes with.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { vec4 src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { vec4 dst[]; };
layout(push_constant) uniform Push { int count, row; } pc;  // vec4s; invocations per row of the grid

void main()
{
    const int i = int(gl_GlobalInvocationID.y) * pc.row + int(gl_GlobalInvocationID.x);
    if (int(gl_GlobalInvocationID.x) < pc.row && i < pc.count) dst[i] = src[i];
}
