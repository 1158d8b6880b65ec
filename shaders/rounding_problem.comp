#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The texture-rounding domain (render/rounding.hpp rounding_domain, the CPU reference) but its scale:
// textured pixels are free, or Dirichlet on their region's boundary (a 4-neighbour in another region);
// the values are the pixel centres (the identity coordinates) everywhere. Every pixel's boundary flag
// also goes into `features`, the mask whose distance transform gives the regions' inradius
// (region_inradius.comp). Dirichlet pixels mark their region; first-pixel candidates as in
// normal_problem.comp. One word of kinds (4 pixels) per invocation.
#include "problem_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Labels { int labels[]; };
layout(std430, set = 0, binding = 1) readonly buffer Flags { vec2 flags[]; };
layout(std430, set = 0, binding = 2) readonly buffer Region { int region[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Kinds { uint kinds[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Values { float values[]; };  // 2 planes
layout(std430, set = 0, binding = 5) writeonly buffer Features { uint features[]; };  // bytes, as kinds
layout(std430, set = 0, binding = 6) buffer Dirichlet { uint has_dirichlet[]; };
layout(std430, set = 0, binding = 7) buffer First { uint first[]; };

void main()
{
    const int word = word_index();
    if (word < 0) return;
    const int w = pc.width, h = pc.height, n = w * h;
    uint packed = 0u, mask = 0u;
    [[unroll]] for (int j = 0; j < 4; ++j) {
        const int i = 4 * word + j;
        if (i >= n) break;
        const int x = i % w, y = i / w;
        const int r = region[i];
        const bool boundary = (x > 0 && region[i - 1] != r) || (x + 1 < w && region[i + 1] != r) ||
                              (y > 0 && region[i - w] != r) || (y + 1 < h && region[i + w] != r);
        uint kind = KIND_OUTSIDE;
        if (flags[labels[i]].y != 0.0) {
            kind = boundary ? KIND_DIRICHLET : KIND_FREE;
            if (boundary) atomicOr(has_dirichlet[r], 1u);
            if ((x == 0 || region[i - 1] != r) && (y == 0 || region[i - w] != r)) atomicMin(first[r], uint(i));
        }
        packed |= kind << (8 * j);
        if (boundary) mask |= 1u << (8 * j);
        values[i] = float(x) + 0.5;
        values[n + i] = float(y) + 0.5;
    }
    kinds[word] = packed;
    features[word] = mask;
}
