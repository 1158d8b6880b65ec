#version 450
#extension GL_GOOGLE_include_directive : require
// An (almost) empty dispatch on one buffer it reads and writes, so consecutive ones are ordered by a
// barrier as a solver's passes are: the per-dispatch overhead of the traffic model (tools/bench_model.cpp).
#include "common.glsl"

layout(std430, set = 0, binding = 0) buffer Data { uint data[]; };

void main()
{
    if (gl_GlobalInvocationID.x == 0u) data[0] += 1u;
}
