#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The gauge of the render's device-built problems (ops/laplace.hpp apply_gauge, the CPU reference):
// a component of non-outside pixels is one region here (edges join same-region pixels only), so a
// region without a Dirichlet pixel gets its first pixel in scan order as its anchor, turned Dirichlet
// at the value the builder wrote there. With pc.mode 1 the rounding scale is written too,
// scale = strength * radius[region] at textured pixels, 0 elsewhere, and with pc.mode 3 only the
// scale (a new strength on a built domain); with pc.mode 2 the first invocation writes the indirect
// command of normal_rim.comp (64 lanes per group) from the rim list.
// One word of kinds (4 pixels) per invocation; regions and scale four per access (planar4.glsl).
#include "problem_common.glsl"
#include "planar4.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Region { ivec4 region[]; };
layout(std430, set = 0, binding = 1) buffer Kinds { uint kinds[]; };
layout(std430, set = 0, binding = 2) readonly buffer Dirichlet { uint has_dirichlet[]; };
layout(std430, set = 0, binding = 3) readonly buffer First { uint first[]; };
layout(std430, set = 0, binding = 4) readonly buffer Radius { float radius[]; };  // mode 1
layout(std430, set = 0, binding = 5) writeonly buffer Scale { vec4 scale[]; };    // modes 1, 3
layout(std430, set = 0, binding = 6) readonly buffer Rim { uint rim[]; };         // mode 2
layout(std430, set = 0, binding = 7) writeonly buffer Args { uint args[]; };      // mode 2

PLANAR4_LOAD(ivec4, region)
PLANAR4_STORE(vec4, scale)

void main()
{
    const int word = word_index();
    if (word < 0) return;
    if (pc.mode == 2 && word == 0) {
        args[0] = (rim[0] + 63u) / 64u;
        args[1] = 1u;
        args[2] = 1u;
    }
    const int i0 = 4 * word, n = min(4, pc.width * pc.height - i0);
    uint packed = kinds[word];
    const ivec4 r = region_load4(i0, n);
    vec4 s = vec4(0.0);
    [[unroll]] for (int j = 0; j < 4; ++j) {
        if (j >= n) break;
        const uint kind = (packed >> (8 * j)) & 0xffu;
        if (pc.mode != 3 && kind == KIND_FREE && has_dirichlet[r[j]] == 0u && first[r[j]] == uint(i0 + j))
            packed = (packed & ~(0xffu << (8 * j))) | (KIND_DIRICHLET << (8 * j));
        if ((pc.mode == 1 || pc.mode == 3) && kind != KIND_OUTSIDE) s[j] = pc.strength * radius[r[j]];
    }
    if (pc.mode == 1 || pc.mode == 3) scale_store4(i0, n, s);
    if (pc.mode != 3) kinds[word] = packed;
}
