#version 450
#extension GL_GOOGLE_include_directive : require
// Column pass of the 4x LoG for any tap count (log4x_cols.comp streams count <= 16; see log4x_rows.comp):
// dense rows 4j .. 4j+3 of input rows j in
// [band_row0, band_row0 + band_rows) from the rows pass's smooth_x and second_x (4W x H at input-row
// resolution) with the vertical polyphase taps: response = smooth_y * second_x + second_y * smooth_x.
// Each invocation computes one vec4 of dense columns for DN_BLOCK input rows (4 DN_BLOCK dense rows),
// from register windows of both inputs; dst may be a window of the output (dst_base, for dense grids
// larger than one storage-buffer binding).
#include "common.glsl"

const int DN_BLOCK = 8;  // input rows (4 DN_BLOCK dense rows) per invocation: kLog4xWideColBlock in kernels.hpp

layout(std430, set = 0, binding = 0) readonly buffer Smooth { vec4 smooth4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Second { vec4 second4[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Dst { vec4 dst[]; };
layout(std430, set = 0, binding = 3) readonly buffer Taps { vec4 taps[]; };  // [m] smooth, [count + m] second
layout(push_constant) uniform Push {
    int width, height;               // input image (vec4s per dense row = width)
    int lo, count;                   // taps m = lo .. lo + count - 1 (input rows j + m)
    int src_row0, stride_rows;       // smooth4 / second4 row r is input row src_row0 + r
    int band_row0, band_rows;        // input rows whose dense rows this pass writes
    int dst_base;                    // vec4 index in dst of dense row 4 band_row0, column 0
    int channel;                     // plane of smooth4 / second4
    int src_rows;                    // rows of smooth4 / second4 the rows pass wrote
    int pad0;
} pc;

// Row of smooth4 / second4 holding input row y (clamped to the image, then to the rows written: the
// window's last load past the final tap is never used).
int src_row(int y) { return clamp(clamp_index(y, pc.height) - pc.src_row0, 0, pc.src_rows - 1); }

void main()
{
    const int x = int(gl_GlobalInvocationID.x);
    const int j0 = int(gl_GlobalInvocationID.y) * DN_BLOCK;
    if (x >= pc.width || j0 >= pc.band_rows) return;
    const int plane = pc.channel * pc.stride_rows * pc.width + x;
    const int first = pc.band_row0 + j0 + pc.lo;  // input row of window slot 0 at tap 0
    vec4 ws[DN_BLOCK], wd[DN_BLOCK], acc[4 * DN_BLOCK];
    for (int j = 0; j < DN_BLOCK; ++j) {
        const int at = plane + src_row(first + j) * pc.width;
        ws[j] = smooth4[at];
        wd[j] = second4[at];
    }
    for (int k = 0; k < 4 * DN_BLOCK; ++k) acc[k] = vec4(0.0);
    for (int m = 0; m < pc.count; ++m) {
        const vec4 tg = taps[m], td = taps[pc.count + m];
        for (int j = 0; j < DN_BLOCK; ++j)
            for (int s = 0; s < 4; ++s) acc[4 * j + s] += tg[s] * wd[j] + td[s] * ws[j];
        for (int j = 0; j < DN_BLOCK - 1; ++j) {
            ws[j] = ws[j + 1];
            wd[j] = wd[j + 1];
        }
        const int at = plane + src_row(first + m + DN_BLOCK) * pc.width;
        ws[DN_BLOCK - 1] = smooth4[at];
        wd[DN_BLOCK - 1] = second4[at];
    }
    for (int j = 0; j < DN_BLOCK; ++j)
        if (j0 + j < pc.band_rows)
            for (int s = 0; s < 4; ++s) dst[pc.dst_base + (4 * (j0 + j) + s) * pc.width + x] = acc[4 * j + s];
}
