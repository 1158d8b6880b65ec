#version 450
#extension GL_GOOGLE_include_directive : require
// Corner averaging, one lane per lattice corner (track/registration.hpp): the weighted mean of the rigid
// predictions of its <= 4 cells (weight: the cell's line weight times its distinctiveness) and of the
// pin terms of the pinned cells using it (each pinned prediction shifted to carry `from` onto `to`,
// weight pin_weight), gathered in the CPU's order (cells ascending, then pins) without atomics. Writes
// the new position and the corner's movement.
#include "registration.glsl"

struct Pin {
    vec4 uv_to;  // bilinear (u, v) of `from` in its cell, `to`
    ivec4 cell;  // x: the pinned cell
};

layout(std430, set = 0, binding = 0) readonly buffer Cells { Cell cells[]; };
layout(std430, set = 0, binding = 1) readonly buffer Distinct { float distinct[]; };
layout(std430, set = 0, binding = 2) readonly buffer Prediction { vec2 prediction[]; };
layout(std430, set = 0, binding = 3) readonly buffer CornerCells { ivec4 corner_cells[]; };  // 4 * cell + slot, or -1
layout(std430, set = 0, binding = 4) readonly buffer CornerPinOffsets { int corner_pin_offset[]; };  // corners + 1
layout(std430, set = 0, binding = 5) readonly buffer CornerPins { ivec2 corner_pins[]; };  // (pin, slot)
layout(std430, set = 0, binding = 6) readonly buffer Pins { Pin pins[]; };
layout(std430, set = 0, binding = 7) buffer Pos { vec2 pos[]; };
layout(std430, set = 0, binding = 8) writeonly buffer Moved { float moved[]; };

void main()
{
    const int k = int(gl_GlobalInvocationID.x);
    if (k >= pc.corners) return;
    precise vec2 acc = vec2(0.0);
    precise float w = 0.0;
    const ivec4 cc = corner_cells[k];
    for (int s = 0; s < 4; ++s) {
        const int e = cc[s];
        if (e < 0) continue;
        const int ci = e >> 2;
        precise float wc = cells[ci].weight * distinct[ci];
        acc += wc * prediction[e];
        w += wc;
    }
    for (int t = corner_pin_offset[k]; t < corner_pin_offset[k + 1]; ++t) {
        const ivec2 ps = corner_pins[t];
        const Pin p = pins[ps.x];
        const int base = 4 * p.cell.x;
        const vec2 at = patch_point(prediction[base], prediction[base + 1], prediction[base + 2], prediction[base + 3],
                                    p.uv_to.xy);
        precise vec2 shift = p.uv_to.zw - at;
        acc += pc.pin_weight * (prediction[base + ps.y] + shift);
        w += pc.pin_weight;
    }
    precise vec2 next = acc / w;
    moved[k] = length(next - pos[k]);
    pos[k] = next;
}
