#version 450
#extension GL_GOOGLE_include_directive : require
// Sum of the corners' movements (one workgroup; the host divides by the corner count for the radius
// schedule of track/registration.hpp).
#include "registration.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Moved { float moved[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Total { float total[]; };

const int LANES = 256;  // local_size_x of registration_movement in kernels.cpp
shared float partial[LANES];

void main()
{
    const int lane = int(gl_LocalInvocationID.x);
    float s = 0.0;
    for (int i = lane; i < pc.corners; i += LANES) s += moved[i];
    partial[lane] = s;
    barrier();
    for (int h = LANES / 2; h > 0; h >>= 1) {
        if (lane < h) partial[lane] += partial[lane + h];
        barrier();
    }
    if (lane == 0) total[0] = partial[0];
}
