// The ARAP registration's kernel declarations with their embedded SPIR-V (registration_kernels.hpp).
#include "registration_kernels.hpp"

#include "celkit/shaders/registration_corners.spv.h"
#include "celkit/shaders/registration_deform.spv.h"
#include "celkit/shaders/registration_fill.spv.h"
#include "celkit/shaders/registration_fit.spv.h"
#include "celkit/shaders/registration_match.spv.h"
#include "celkit/shaders/registration_movement.spv.h"

namespace celkit::track::registration_gpu {

namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
}

// Registration: block matching one workgroup of 64 lanes per cell (LANES in registration_match.comp),
// the empty-cell fill and the movement sum one workgroup of 256 (LANES in registration_movement.comp),
// per-cell and per-corner passes 64 lanes along x, the dense deformation 8 x 8 pixels.
const gpu::TypedKernel<RegistrationPush> registration_match{"registration_match", celkit_spirv_registration_match, {B, B, B, B, B, B}, {64, 1, 1}};
const gpu::TypedKernel<RegistrationPush> registration_fill{"registration_fill", celkit_spirv_registration_fill, {B, B, B, B, B}, {256, 1, 1}};
const gpu::TypedKernel<RegistrationPush> registration_fit{"registration_fit", celkit_spirv_registration_fit, {B, B, B, B, B}, {64, 1, 1}};
const gpu::TypedKernel<RegistrationPush> registration_corners{"registration_corners", celkit_spirv_registration_corners, {B, B, B, B, B, B, B, B, B}, {64, 1, 1}};
const gpu::TypedKernel<RegistrationPush> registration_movement{"registration_movement", celkit_spirv_registration_movement, {B, B}, {256, 1, 1}};
const gpu::TypedKernel<RegistrationPush> registration_deform{"registration_deform", celkit_spirv_registration_deform, {B, B, B, B, B}, {8, 8, 1}};

}  // namespace celkit::track::registration_gpu
