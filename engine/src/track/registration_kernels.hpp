// The ARAP registration's kernels (shaders/registration_*.comp), declared beside the GPU path that owns
// them (registration_gpu.cpp), with their push constants and the std430 structs they read.
#pragma once

#include <cstdint>

#include "celkit/gpu/kernel.hpp"

namespace celkit::track::registration_gpu {

// ARAP registration (track/registration.hpp, shaders/registration_*.comp). One push block for all of
// them (shaders/registration.glsl); RegistrationCell and RegistrationPin mirror its std430 structs.
struct RegistrationPush {
    std::int32_t cells, corners, radius, max_ring;
    std::int32_t field_width, field_height, width, height;  // target distance field; source (mask) size
    float outside, prior, empty_weight, distinct_gap;
    float pin_weight;
    std::int32_t x0, y0, cell;
    std::int32_t cells_x, cells_y, pad0, pad1;
};
static_assert(sizeof(RegistrationPush) == 80);
struct RegistrationCell {
    std::int32_t corners[4];                 // lattice corner ids: tl, tr, bl, br
    std::int32_t first, count, i, j;         // line pixels [first, first + count) of the uv list; grid cell
    float weight;                            // clamp(count / cell, empty_weight, 1)
    std::int32_t ring;                       // empty-cell fill pass (0: has line pixels, -1: never filled)
    std::int32_t pad0, pad1;
};
static_assert(sizeof(RegistrationCell) == 48);
struct RegistrationPin {
    float u, v, to_x, to_y;  // bilinear coordinates of `from` in its cell; `to`
    std::int32_t cell, pad0, pad1, pad2;
};
static_assert(sizeof(RegistrationPin) == 32);
// registration_match.comp's shared arrays (MAX_SIDE, MAX_PIXELS) hold the limits of the GPU path,
// kRegistrationGpuMaxRadius and kRegistrationGpuMaxCellPixels in track/registration.hpp.

extern const gpu::TypedKernel<RegistrationPush> registration_match;     // field, cells, uv, pos -> disp, distinct (1 workgroup per cell)
extern const gpu::TypedKernel<RegistrationPush> registration_fill;      // cells, grid, ring offsets, ring cells, disp (1 workgroup)
extern const gpu::TypedKernel<RegistrationPush> registration_fit;       // cells, rest, pos, disp -> predictions (1 lane per cell)
extern const gpu::TypedKernel<RegistrationPush> registration_corners;   // cells, distinct, predictions, adjacency, pins -> pos, moved
extern const gpu::TypedKernel<RegistrationPush> registration_movement;  // moved -> total (1 workgroup)
extern const gpu::TypedKernel<RegistrationPush> registration_deform;    // mask, grid, corner ids, pos -> deformation (1 lane per pixel)

}  // namespace celkit::track::registration_gpu
