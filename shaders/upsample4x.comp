#version 450
#extension GL_GOOGLE_include_directive : require
// Bilinear 4x super-resolution: dense pixel X samples the input at u = (X + 0.5) / 4 - 0.5 (pixel
// centres aligned), clamp-to-edge. One invocation per input pixel writes its 4x4 dense block (four vec4
// stores: dense rows are 4W floats, so every block row is vec4-aligned); the
// sub-pixel offsets -0.375, -0.125, 0.125, 0.375 make the bilinear weights constants. Only input rows
// [row0, row0 + rows) are produced (a band, for images whose dense grid exceeds one binding); reads
// clamp to the whole input, so a band equals the same rows of the full result.
#include "common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Src { float src[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dst { vec4 dst[]; };  // dense rows: 4W floats = W vec4s
layout(push_constant) uniform Push { int width; int height; int row0; int rows; } pc;

void main()
{
    const int x = int(gl_GlobalInvocationID.x);
    const int band_y = int(gl_GlobalInvocationID.y);
    if (x >= pc.width || band_y >= pc.rows) return;
    const int y = pc.row0 + band_y;
    const int c = int(gl_GlobalInvocationID.z);
    const int plane = c * pc.width * pc.height;
    float v[3][3];
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
            v[j][i] = src[plane + clamp_index(y + j - 1, pc.height) * pc.width + clamp_index(x + i - 1, pc.width)];
    // Dense offset s in 0..3: left neighbour index (0 = x-1, 1 = x) and weight of the right one.
    const int lo[4] = int[4](0, 0, 1, 1);
    const float f[4] = float[4](0.625, 0.875, 0.125, 0.375);
    const int dense_plane = c * pc.width * 4 * pc.rows;  // in vec4s
    for (int sy = 0; sy < 4; ++sy) {
        float row[3];
        for (int i = 0; i < 3; ++i) row[i] = mix(v[lo[sy]][i], v[lo[sy] + 1][i], f[sy]);
        vec4 block;
        for (int sx = 0; sx < 4; ++sx) block[sx] = mix(row[lo[sx]], row[lo[sx] + 1], f[sx]);
        dst[dense_plane + (4 * band_y + sy) * pc.width + x] = block;  // one vec4 store per dense row
    }
}
