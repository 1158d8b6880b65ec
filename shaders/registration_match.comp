#version 450
#extension GL_GOOGLE_include_directive : require
// Block matching of one lattice cell per workgroup (track/registration.hpp, block matching of
// register_frames_cpu): the cell's line pixels are carried by its current bilinear patch into shared
// memory; lane l evaluates the integer displacements o = l, l + LANES, ... of the (2r+1)^2 window (row
// major from (-r, -r)), each a sequential sum over the pixels in the CPU's order (so the energies are
// the CPU's bit for bit); a shared-memory reduction picks the best by (energy, |d|^2, window order),
// which is the CPU's scan rule. While r >= 3 the distinctiveness (second best at Chebyshev >= 3 px) is
// updated; then the sub-pixel pattern search (steps 1/2, 1/4, 1/8 px), each energy a workgroup sum (in
// another order than the CPU's: equal up to float rounding). Output: the cell's displacement.
#include "registration.glsl"
#include "registration_field.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Cells { Cell cells[]; };
layout(std430, set = 0, binding = 2) readonly buffer Uv { vec2 uv[]; };  // line pixels, cell coordinates
layout(std430, set = 0, binding = 3) readonly buffer Pos { vec2 pos[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Disp { vec2 disp[]; };
layout(std430, set = 0, binding = 5) buffer Distinct { float distinct[]; };

const int LANES = 64;        // local_size_x of registration_match in kernels.cpp
const int MAX_PIXELS = 1024;  // kRegistrationGpuMaxCellPixels
const int MAX_SIDE = 49;      // 2 * kRegistrationGpuMaxRadius + 1
const int KEY_STRIDE = 4096;  // key = |d|^2 * KEY_STRIDE + window index (window < 4096)
const float INF = 3.0e38;  // above every energy (finite, at most n * max_distance + prior)

shared vec2 px[MAX_PIXELS];
shared int base[MAX_PIXELS];  // field index of each pixel's nearest pixel (fast path)
shared int bounds[4];         // nearest pixels' bounding box: x0, y0, x1, y1
shared float energies[MAX_SIDE * MAX_SIDE];
shared float red_e[LANES];
shared int red_key[LANES];

// Workgroup sum of one value per lane (uniform control flow); red_e is free again on return.
float workgroup_sum(float value, int lane)
{
    red_e[lane] = value;
    barrier();
    for (int s = LANES / 2; s > 0; s >>= 1) {
        if (lane < s) red_e[lane] += red_e[lane + s];
        barrier();
    }
    const float total = red_e[0];
    barrier();
    return total;
}

void main()
{
    // Cells beyond maxComputeWorkGroupCount[0] continue in y (uniform per workgroup).
    const int ci = int(gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x), lane = int(gl_LocalInvocationID.x);
    if (ci >= pc.cells) return;
    const Cell c = cells[ci];
    const int first = c.info.x, n = c.info.y;
    if (n == 0) {  // uniform: the fill pass gives it its neighbours' mean
        if (lane == 0) disp[ci] = vec2(0.0);
        return;
    }
    const vec2 q0 = pos[c.corners.x], q1 = pos[c.corners.y], q2 = pos[c.corners.z], q3 = pos[c.corners.w];
    if (lane == 0) bounds = int[4](0x7fffffff, 0x7fffffff, -0x7fffffff, -0x7fffffff);
    barrier();
    ivec4 box = ivec4(0x7fffffff, 0x7fffffff, -0x7fffffff, -0x7fffffff);
    for (int k = lane; k < n; k += LANES) {
        const vec2 p = patch_point(q0, q1, q2, q3, uv[first + k]);
        const ivec2 np = ivec2(floor(p));
        px[k] = p;
        base[k] = np.y * pc.field_width + np.x;
        box = ivec4(min(box.xy, np), max(box.zw, np));
    }
    atomicMin(bounds[0], box.x);
    atomicMin(bounds[1], box.y);
    atomicMax(bounds[2], box.z);
    atomicMax(bounds[3], box.w);
    barrier();

    const int r = pc.radius, side = 2 * r + 1, window = side * side;
    // Every read of the window inside the field: no bounds checks (the CPU's fast path; same values).
    const bool inside = bounds[0] - r >= 0 && bounds[1] - r >= 0 && bounds[2] + r < pc.field_width &&
                        bounds[3] + r < pc.field_height;
    precise float prior = pc.prior * float(n);
    float best = INF;
    int best_key = 0x7fffffff;
    for (int o = lane; o < window; o += LANES) {
        const int dy = o / side - r, dx = o - (o / side) * side - r, d2 = dx * dx + dy * dy;
        precise float e = prior * float(d2);
        if (inside) {
            const int off = dy * pc.field_width + dx;
            for (int k = 0; k < n; ++k) e += field[base[k] + off];
        } else {
            for (int k = 0; k < n; ++k) {
                const vec2 p = px[k];
                e += field_nearest(int(floor(p.x)) + dx, int(floor(p.y)) + dy);
            }
        }
        energies[o] = e;
        const int key = d2 * KEY_STRIDE + o;
        if (e < best || (e == best && key < best_key)) best = e, best_key = key;
    }
    red_e[lane] = best;
    red_key[lane] = best_key;
    barrier();
    for (int s = LANES / 2; s > 0; s >>= 1) {
        if (lane < s) {
            const float e = red_e[lane + s];
            const int key = red_key[lane + s];
            if (e < red_e[lane] || (e == red_e[lane] && key < red_key[lane])) red_e[lane] = e, red_key[lane] = key;
        }
        barrier();
    }
    best = red_e[0];
    const int best_o = red_key[0] % KEY_STRIDE;
    const int best_dy = best_o / side - r, best_dx = best_o - (best_o / side) * side - r;
    barrier();

    // Distinctiveness: the best energy at least 3 px (Chebyshev) from the best, per line pixel.
    if (r >= 3) {
        float second = INF;
        for (int o = lane; o < window; o += LANES) {
            const int dy = o / side - r, dx = o - (o / side) * side - r;
            if (max(abs(dx - best_dx), abs(dy - best_dy)) >= 3) second = min(second, energies[o]);
        }
        red_e[lane] = second;
        barrier();
        for (int s = LANES / 2; s > 0; s >>= 1) {
            if (lane < s) red_e[lane] = min(red_e[lane], red_e[lane + s]);
            barrier();
        }
        if (lane == 0) {
            const float gap = (red_e[0] - best) / float(n);
            distinct[ci] = clamp(gap / pc.distinct_gap, pc.empty_weight, 1.0);
        }
        barrier();
    }

    // Sub-pixel pattern search on the bilinear energy; every lane holds the same d and e0.
    vec2 d = vec2(float(best_dx), float(best_dy));
    float e0 = 0.0;
    for (int m = -1; m < 12; ++m) {  // m = -1: the energy at the integer best
        const float step = 0.5 / float(1 << max(m / 4, 0));
        const int dir = m & 3;
        const vec2 move = m < 0 ? vec2(0.0)
                                : (dir == 0 ? vec2(step, 0.0)
                                            : dir == 1 ? vec2(-step, 0.0) : dir == 2 ? vec2(0.0, step) : vec2(0.0, -step));
        const vec2 t = d + move;
        float partial = 0.0;
        for (int k = lane; k < n; k += LANES) {
            precise vec2 p = px[k] + t;
            partial += field_bilinear(p);
        }
        const float data = workgroup_sum(partial, lane);
        precise float e = prior * (t.x * t.x + t.y * t.y) + data;
        if (m < 0)
            e0 = e;
        else if (e < e0)
            e0 = e, d = t;
    }
    if (lane == 0) disp[ci] = d;
}
