#version 450
#extension GL_GOOGLE_include_directive : require
// ARAP step, one lane per cell (track/registration.hpp): the rigid transform (2D Procrustes, no scale)
// that best maps the cell's rest corners onto its current corners moved by its displacement, written as
// the cell's 4 predicted corners. cos/sin of the angle come from (den, num) / |(den, num)| rather than
// the device's cos(atan(num, den)) (Vulkan allows 2^-11 absolute error for sin/cos).
#include "registration.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Cells { Cell cells[]; };
layout(std430, set = 0, binding = 1) readonly buffer Rest { vec2 rest[]; };
layout(std430, set = 0, binding = 2) readonly buffer Pos { vec2 pos[]; };
layout(std430, set = 0, binding = 3) readonly buffer Disp { vec2 disp[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Prediction { vec2 prediction[]; };  // 4 per cell

void main()
{
    const int ci = int(gl_GlobalInvocationID.x);
    if (ci >= pc.cells) return;
    const ivec4 id = cells[ci].corners;
    const vec2 dv = disp[ci];
    vec2 a[4], b[4];
    precise vec2 ac = vec2(0.0), bc = vec2(0.0);
    for (int k = 0; k < 4; ++k) {
        a[k] = rest[id[k]];
        b[k] = pos[id[k]] + dv;
        ac += 0.25 * a[k];
        bc += 0.25 * b[k];
    }
    precise float num = 0.0, den = 0.0;
    for (int k = 0; k < 4; ++k) {
        precise vec2 da = a[k] - ac, db = b[k] - bc;
        num += da.x * db.y - da.y * db.x;
        den += da.x * db.x + da.y * db.y;
    }
    const float len = sqrt(num * num + den * den);
    const float co = len > 0.0 ? den / len : 1.0, si = len > 0.0 ? num / len : 0.0;  // atan2(0, 0) = 0
    for (int k = 0; k < 4; ++k) {
        precise vec2 da = a[k] - ac;
        precise vec2 p = vec2(co * da.x - si * da.y + bc.x, si * da.x + co * da.y + bc.y);
        prediction[4 * ci + k] = p;
    }
}
