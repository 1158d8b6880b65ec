#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The Lumo normal problem (render/normals.hpp normal_problem, the CPU reference) but its rim values:
// shaded pixels are free, or Dirichlet on a silhouette (a 4-neighbour q with a different group and a
// level <= the pixel's: q is not "inside" as seen from the pixel's region); unit weights towards
// same-region right and down neighbours; values 0. A silhouette pixel joins the rim list (its value is
// normal_rim.comp's) and marks its region as holding a Dirichlet pixel; a pixel with no same-region
// pixel left of it or above it is a candidate for its region's first pixel in scan order (the gauge's
// anchor, region_anchor.comp). One word of kinds (4 pixels) per invocation.
#include "problem_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { int labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };  // per label: shaded, textured
layout(std430, set = 0, binding = 2) readonly buffer Region { int region[]; };
layout(std430, set = 0, binding = 3) readonly buffer Keys { ivec2 keys[]; };  // surface_keys.comp
layout(std430, set = 0, binding = 4) writeonly buffer Kinds { uint kinds[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Weights { float weights[]; };  // right, down planes
layout(std430, set = 0, binding = 6) writeonly buffer Values { float values[]; };    // 2 planes
layout(std430, set = 0, binding = 7) buffer Dirichlet { uint has_dirichlet[]; };     // per region
layout(std430, set = 0, binding = 8) buffer First { uint first[]; };                 // per region
layout(std430, set = 0, binding = 9) buffer Rim { uint rim[]; };                     // count, then pixels

void main()
{
    const int word = word_index();
    if (word < 0) return;
    const int w = pc.width, h = pc.height, n = w * h;
    uint packed = 0u;
    [[unroll]] for (int j = 0; j < 4; ++j) {
        const int i = 4 * word + j;
        if (i >= n) break;
        const int x = i % w, y = i / w;
        uint kind = KIND_OUTSIDE;
        float right = 0.0, down = 0.0;
        if (flags[labels[i]].x != 0.0) {
            const int r = region[i];
            if (x + 1 < w && region[i + 1] == r) right = 1.0;
            if (y + 1 < h && region[i + w] == r) down = 1.0;
            const ivec2 k = keys[i];
            bool silhouette = false;
            const ivec2 nb[4] = ivec2[4](ivec2(x - 1, y), ivec2(x + 1, y), ivec2(x, y - 1), ivec2(x, y + 1));
            [[unroll]] for (int m = 0; m < 4; ++m) {
                if (nb[m].x < 0 || nb[m].y < 0 || nb[m].x >= w || nb[m].y >= h) continue;
                const ivec2 q = keys[nb[m].y * w + nb[m].x];
                if (q.x != k.x && q.y <= k.y) silhouette = true;
            }
            kind = silhouette ? KIND_DIRICHLET : KIND_FREE;
            if (silhouette) {
                atomicOr(has_dirichlet[r], 1u);
                rim[1 + atomicAdd(rim[0], 1u)] = uint(i);
            }
            if ((x == 0 || region[i - 1] != r) && (y == 0 || region[i - w] != r)) atomicMin(first[r], uint(i));
        }
        packed |= kind << (8 * j);
        weights[i] = right;
        weights[n + i] = down;
        values[i] = 0.0;
        values[n + i] = 0.0;
    }
    kinds[word] = packed;
}
