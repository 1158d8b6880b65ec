#version 450
#extension GL_GOOGLE_include_directive : require
// Texture sampling of one region (ops/texture_sample.hpp): at the pixels of label pc.label, the
// mipmapped texture through its repeat, trilinear sampler at texel = map * coords. The level of detail
// is computed here, as texture_lod() of the CPU reference does, from one-sided differences of the
// coordinate map toward same-label neighbours, and given to textureLod.
//
// Each invocation covers BLOCK consecutive pixels of a row (kTextureSampleBlock in kernels.hpp): the
// row's labels and coordinates (BLOCK + 2 with the left and right neighbours) are read once for all of
// them, and the row above is read only where the row below cannot give the vertical difference. On
// lavapipe, where every non-uniform buffer read is a per-lane loop, that is 20% less time than one
// pixel per invocation with all neighbours read; the texture reads are about 40% of what remains.
// lavapipe runs the whole shader under the lane mask even when no lane is active (an early return or
// an `if`, divergent or uniform, skips nothing: a dispatch where no pixel has the label costs 60% of
// one where all have it), so the dispatch covers only the rectangle [x0, x1) x [y0, y1).
#include "common.glsl"

layout(set = 0, binding = 0) uniform sampler2D tex;
layout(std430, set = 0, binding = 1) readonly buffer Coords { float coords[]; };  // 2 planes
layout(std430, set = 0, binding = 2) readonly buffer Labels { int labels[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Dst { float dst[]; };      // 4 planes
layout(push_constant) uniform Push {
    int width, height, label, pad0;
    int x0, y0, x1, y1;  // pixels written: [x0, x1) x [y0, y1) (the label's bounds)
    float m[6];     // texel = (m0 x + m1 y + m2, m3 x + m4 y + m5)
    vec2 inv_size;  // 1 / level-0 size: texel -> normalised coordinates
    float max_lod;  // levels - 1
    float pad1;
} pc;

const int BLOCK = 4;

void main()
{
    const int x0 = pc.x0 + int(gl_GlobalInvocationID.x) * BLOCK, y = pc.y0 + int(gl_GlobalInvocationID.y);
    if (x0 >= pc.x1 || y >= pc.y1) return;
    const int w = pc.width, plane = w * pc.height, label = pc.label;
    const int row = y * w, below = min(y + 1, pc.height - 1) * w, above = max(y - 1, 0) * w;
    // Pixels x0 - 1 .. x0 + BLOCK of this row (constant indices after unrolling: registers); reads at
    // clamped columns are always in bounds, and `own` is false outside the image (neighbours outside
    // the written rectangle count). Labels first: lanes with none of the label's pixels leave before
    // reading coordinates.
    bool own[BLOCK + 2];
    bool any = false;
    for (int k = 0; k < BLOCK + 2; ++k) {
        const int x = x0 - 1 + k;
        own[k] = x >= 0 && x < w && labels[row + clamp(x, 0, w - 1)] == label;
        if (k >= 1 && k <= BLOCK) any = any || own[k];
    }
    if (!any) return;
    vec2 c[BLOCK + 2];
    for (int k = 0; k < BLOCK + 2; ++k) {
        const int xi = clamp(x0 - 1 + k, 0, w - 1);
        c[k] = vec2(coords[row + xi], coords[row + xi + plane]);
    }

    const mat2 a = mat2(pc.m[0], pc.m[3], pc.m[1], pc.m[4]);  // column-major
    const vec2 b = vec2(pc.m[2], pc.m[5]);
    for (int k = 1; k <= BLOCK; ++k) {
        const int x = x0 - 1 + k, xi = min(x, w - 1);
        // Forward difference toward a same-label neighbour, else backward, else none.
        const vec2 dx = own[k + 1] ? c[k + 1] - c[k] : (own[k - 1] ? c[k] - c[k - 1] : vec2(0.0));
        vec2 dy = vec2(0.0);
        if (y + 1 < pc.height && labels[below + xi] == label)
            dy = vec2(coords[below + xi], coords[below + xi + plane]) - c[k];
        else if (y > 0 && labels[above + xi] == label)
            dy = c[k] - vec2(coords[above + xi], coords[above + xi + plane]);
        const vec2 tdx = a * dx, tdy = a * dy;
        const float rho2 = max(dot(tdx, tdx), dot(tdy, tdy));
        const float lod = min(rho2 > 1.0 ? 0.5 * log2(rho2) : 0.0, pc.max_lod);  // log2 rho, no log2(0)
        const vec4 rgba = textureLod(tex, (a * c[k] + b) * pc.inv_size, lod);
        if (own[k] && x < pc.x1) {
            const int i = row + x;
            dst[i] = rgba.r;
            dst[i + plane] = rgba.g;
            dst[i + 2 * plane] = rgba.b;
            dst[i + 3 * plane] = rgba.a;
        }
    }
}
