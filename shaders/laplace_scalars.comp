#version 450
#extension GL_GOOGLE_include_directive : require
// One workgroup: sums the per-workgroup partials of a dot-product kernel and runs the scalar part of
// preconditioned conjugate gradients on the state buffer, per channel, so the iteration never waits on
// the host. A converged channel is frozen (alpha = 0) while others continue.
//   mode 0 (cnorm): cnorm = slot 0
//   mode 1 (rr0):   rr0 = rr = slot 0
//   mode 2 (init):  rr = slot 0, rz = slot 1; threshold = max(tol^2 * (cnorm or 1 if 0), floor^2 * rr0);
//                   running = rr > threshold; iterations = 0
//   mode 3 (alpha): alpha = running && pq > 0 ? rz / pq : 0 (pq = slot 0)
//   mode 4 (beta):  rr = slot 0; beta = rz_new / rz; rz = rz_new (slot 1); iterations += any running;
//                   running &= rr > threshold && iterations < max_iterations
// The iterations' dispatches are indirect (args: pc.shapes live VkDispatchIndirectCommands, then as
// many templates): init copies the templates in, and once no channel runs, beta zeroes them, so the
// rest of a recorded chunk costs nothing.
#extension GL_KHR_shader_subgroup_arithmetic : require

layout(local_size_x = 256) in;

#include "laplace_modes.glsl"
#include "laplace_state.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Partials { vec4 partials[]; };
layout(std430, set = 0, binding = 1) buffer State { LaplaceState state; };
layout(std430, set = 0, binding = 2) buffer Args { uint args[]; };
layout(push_constant) uniform Push {
    int mode, groups, channels, max_iterations;
    float tol2, floor2;
    int shapes, pad1;
} pc;

shared vec4 sum_a[256], sum_b[256];

void main()
{
    const uint lane = gl_LocalInvocationIndex;
    vec4 a = vec4(0.0), b = vec4(0.0);
    for (int g = int(lane); g < pc.groups; g += 256) {
        a += partials[2 * g];
        b += partials[2 * g + 1];
    }
    a = subgroupAdd(a);
    b = subgroupAdd(b);
    if (subgroupElect()) {
        sum_a[gl_SubgroupID] = a;
        sum_b[gl_SubgroupID] = b;
    }
    barrier();
    if (lane != 0) return;
    vec4 s0 = vec4(0.0), s1 = vec4(0.0);
    for (uint s = 0; s < gl_NumSubgroups; ++s) {
        s0 += sum_a[s];
        s1 += sum_b[s];
    }
    bvec4 used = bvec4(pc.channels > 0, pc.channels > 1, pc.channels > 2, pc.channels > 3);
    if (pc.mode == ScalarsMode_cnorm) {
        state.cnorm = s0;
    } else if (pc.mode == ScalarsMode_rr0) {
        state.rr0 = s0;
        state.rr = s0;
    } else if (pc.mode == ScalarsMode_init) {
        state.rr = s0;
        state.rz = s1;
        const vec4 base = mix(state.cnorm, vec4(1.0), equal(state.cnorm, vec4(0.0)));
        state.threshold = max(pc.tol2 * base, pc.floor2 * state.rr0);
        state.running = uvec4(used) * uvec4(greaterThan(s0, state.threshold)) * uint(pc.max_iterations > 0);
        state.counters = uvec4(0);
        const bool go = any(bvec4(state.running));
        for (int i = 0; i < 3 * pc.shapes; ++i) args[i] = go ? args[3 * pc.shapes + i] : 0u;
    } else if (pc.mode == ScalarsMode_alpha) {
        const bvec4 ok = bvec4(state.running);
        vec4 alpha = vec4(0.0);
        for (int c = 0; c < 4; ++c)
            if (ok[c] && s0[c] > 0.0) alpha[c] = state.rz[c] / s0[c];
        state.alpha = alpha;
    } else if (pc.mode == ScalarsMode_beta) {
        const bool any_running = any(bvec4(state.running));
        vec4 beta = vec4(0.0);
        for (int c = 0; c < 4; ++c)
            if (state.running[c] != 0u && state.rz[c] > 0.0) beta[c] = s1[c] / state.rz[c];
        state.beta = beta;
        state.rz = s1;
        state.rr = s0;
        if (any_running) state.counters.x += 1u;
        const bool more = int(state.counters.x) < pc.max_iterations;
        uvec4 running = state.running;
        for (int c = 0; c < 4; ++c)
            // NaN compares false: a broken channel stops instead of spinning.
            running[c] = running[c] != 0u && more && s0[c] > state.threshold[c] ? 1u : 0u;
        state.running = running;
        if (!any(bvec4(running)))
            for (int i = 0; i < 3 * pc.shapes; ++i) args[i] = 0u;
    }
}
