#version 450
#extension GL_GOOGLE_include_directive : require
// The device's fused multiply-add rate as a compute kernel sees it: each invocation runs `iters` rounds
// of eight independent vec4 FMA chains in registers and stores one vec4 (so the work is not removed);
// the arithmetic yardstick of `celkit bench filters`, beside copy_vec4's bandwidth.
#include "common.glsl"

layout(std430, set = 0, binding = 0) writeonly buffer Dst { vec4 dst[]; };
layout(push_constant) uniform Push { int count, row, iters; float b; } pc;  // invocations per grid row: row

void main()
{
    const int i = int(gl_GlobalInvocationID.y) * pc.row + int(gl_GlobalInvocationID.x);
    if (int(gl_GlobalInvocationID.x) >= pc.row || i >= pc.count) return;
    vec4 a[8];
    for (int k = 0; k < 8; ++k) a[k] = vec4(float(i + k));
    for (int n = 0; n < pc.iters; ++n)
        for (int k = 0; k < 8; ++k) a[k] = fma(a[k], vec4(pc.b), vec4(1.0 - pc.b));
    vec4 s = vec4(0.0);
    for (int k = 0; k < 8; ++k) s += a[k];
    dst[i] = s;
}
