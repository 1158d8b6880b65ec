#version 450
#extension GL_GOOGLE_include_directive : require
// Column pass of the 4x LoG for up to 16 taps per phase (sigma <= 1.6; log4x_cols_wide.comp takes any
// count; see log4x_rows.comp): dense rows 4j .. 4j+3 of input rows j in [band_row0, band_row0 +
// band_rows) from the rows pass's smooth_x and second_x (4W x H at input-row resolution) with the
// vertical polyphase taps: response = smooth_y * second_x + second_y * smooth_x. Each invocation streams
// one vec4 of dense columns down stream_run(band_rows) input rows: both inputs' 16-row windows and the
// taps stay in registers (constant indices; the newest row enters the last slot, and the first
// 16 - count slots weigh 0), so each input vec4 is read about once. dst may be a window of the output
// (dst_base), for dense grids larger than one storage-buffer binding.
#include "common.glsl"

const int MAX_TAPS = 16;  // kLog4xStreamTaps in kernels.hpp

layout(std430, set = 0, binding = 0) readonly buffer Smooth { vec4 smooth4[]; };
layout(std430, set = 0, binding = 1) readonly buffer Second { vec4 second4[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Dst { vec4 dst[]; };
layout(std430, set = 0, binding = 3) readonly buffer Taps { vec4 taps[]; };  // [m] smooth, [count + m] second
layout(push_constant) uniform Push {
    int width, height;          // input image (vec4s per dense row = width)
    int lo, count;              // taps m = lo .. lo + count - 1 (input rows j + m)
    int src_row0, stride_rows;  // smooth4 / second4 row r is input row src_row0 + r
    int band_row0, band_rows;   // input rows whose dense rows this pass writes
    int dst_base;               // vec4 index in dst of dense row 4 band_row0, column 0
    int channel;                // plane of smooth4 / second4
    int src_rows;               // rows of smooth4 / second4 the rows pass wrote
    int pad0;
} pc;

// Row of smooth4 / second4 holding input row y (clamped to the image, then to the rows written).
int src_row(int y) { return clamp(clamp_index(y, pc.height) - pc.src_row0, 0, pc.src_rows - 1); }

void main()
{
    const int x = int(gl_GlobalInvocationID.x);
    const int run = stream_run(pc.band_rows);
    const int j0 = int(gl_GlobalInvocationID.y) * run;
    if (x >= pc.width || j0 >= pc.band_rows) return;
    const int plane = pc.channel * pc.stride_rows * pc.width + x;
    const int skip = MAX_TAPS - pc.count;
    const int first = pc.band_row0 + j0 + pc.lo - skip;  // input row in slot 0 for output row j0
    vec4 tg[MAX_TAPS], td[MAX_TAPS], ws[MAX_TAPS], wd[MAX_TAPS];
    for (int m = 0; m < MAX_TAPS; ++m) {
        const bool used = m >= skip;
        tg[m] = used ? taps[m - skip] : vec4(0.0);
        td[m] = used ? taps[pc.count + m - skip] : vec4(0.0);
        if (m > 0) {
            const int at = plane + src_row(first + m - 1) * pc.width;
            ws[m] = smooth4[at];
            wd[m] = second4[at];
        }
    }
    const int rows = min(run, pc.band_rows - j0);
    for (int j = 0; j < rows; ++j) {
        for (int m = 0; m < MAX_TAPS - 1; ++m) {
            ws[m] = ws[m + 1];
            wd[m] = wd[m + 1];
        }
        const int at = plane + src_row(first + j + MAX_TAPS - 1) * pc.width;
        ws[MAX_TAPS - 1] = smooth4[at];
        wd[MAX_TAPS - 1] = second4[at];
        vec4 acc[4] = vec4[4](vec4(0.0), vec4(0.0), vec4(0.0), vec4(0.0));
        for (int m = 0; m < MAX_TAPS; ++m)
            for (int s = 0; s < 4; ++s) acc[s] += tg[m][s] * wd[m] + td[m][s] * ws[m];
        const int o = pc.dst_base + 4 * (j0 + j) * pc.width + x;
        for (int s = 0; s < 4; ++s) dst[o + s * pc.width] = acc[s];
    }
}
