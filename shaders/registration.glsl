// Shared by the registration kernels (track/registration.hpp, registration_*.comp): the push block
// (RegistrationPush in kernels.hpp), the per-cell record (RegistrationCell) and the bilinear helpers of
// the CPU reference (registration_cpu.cpp), written `precise` so that no multiply-add is fused and
// carried pixel positions round as on the CPU.
#include "common.glsl"

layout(push_constant) uniform Push {
    int cells, corners, radius, max_ring;
    int field_width, field_height, width, height;  // target distance field; source (mask) size
    float outside, prior, empty_weight, distinct_gap;
    float pin_weight;
    int x0, y0, cell;
    int cells_x, cells_y, pad0, pad1;
} pc;

struct Cell {
    ivec4 corners;  // lattice corner ids: top-left, top-right, bottom-left, bottom-right
    ivec4 info;     // first line pixel, line pixel count, grid i, grid j
    float weight;   // clamp(count / cell, empty_weight, 1)
    int ring;       // empty-cell fill pass (0: has line pixels; -1: never filled)
    int pad0, pad1;
};

// Bilinear patch of the corners q0..q3 (tl, tr, bl, br) at (u, v), as bilinear() of the CPU reference.
vec2 patch_point(vec2 q0, vec2 q1, vec2 q2, vec2 q3, vec2 uv)
{
    precise float wa = (1.0 - uv.x) * (1.0 - uv.y), wb = uv.x * (1.0 - uv.y), wc = (1.0 - uv.x) * uv.y,
                  wd = uv.x * uv.y;
    precise vec2 p = vec2(wa * q0.x + wb * q1.x + wc * q2.x + wd * q3.x, wa * q0.y + wb * q1.y + wc * q2.y + wd * q3.y);
    return p;
}
