// Kernel declarations with their embedded SPIR-V (see kernels.hpp).
#include "celkit/gpu/kernels.hpp"

#include "celkit/shaders/conv_cols.spv.h"
#include "celkit/shaders/conv_cols_wide.spv.h"
#include "celkit/shaders/copy_vec4.spv.h"
#include "celkit/shaders/fma_vec4.spv.h"
#include "celkit/shaders/distance_columns.spv.h"
#include "celkit/shaders/distance_jfa.spv.h"
#include "celkit/shaders/distance_rows.spv.h"
#include "celkit/shaders/distance_signed.spv.h"
#include "celkit/shaders/conv_rows.spv.h"
#include "celkit/shaders/log_cols.spv.h"
#include "celkit/shaders/log_cols_wide.spv.h"
#include "celkit/shaders/log_negative_mask.spv.h"
#include "celkit/shaders/log_rows.spv.h"
#include "celkit/shaders/log4x_cols.spv.h"
#include "celkit/shaders/log4x_cols_wide.spv.h"
#include "celkit/shaders/log4x_rows.spv.h"
#include "celkit/shaders/upsample4x.spv.h"
#include "celkit/shaders/segment_outline_inputs.spv.h"

#include "celkit/shaders/texture_sample.spv.h"
#include "celkit/shaders/composite.spv.h"
#include "celkit/shaders/normals_complete.spv.h"
#include "celkit/shaders/rounding_weights.spv.h"
#include "celkit/shaders/compose_coords.spv.h"
#include "celkit/shaders/pack_rgba8.spv.h"
#include "celkit/shaders/pack_labels.spv.h"
#include "celkit/shaders/morph_over.spv.h"

#include "celkit/shaders/registration_corners.spv.h"
#include "celkit/shaders/registration_deform.spv.h"
#include "celkit/shaders/registration_fill.spv.h"
#include "celkit/shaders/registration_fit.spv.h"
#include "celkit/shaders/registration_match.spv.h"
#include "celkit/shaders/registration_movement.spv.h"

namespace celkit::gpu::kernels {

namespace {
constexpr BindingKind B = BindingKind::storage_buffer;
}

// Filter passes: rows passes 8x8 (x lanes each own 32 outputs, so a 64-wide row of groups would span
// 2048 pixels and leave lanes idle on narrow images), column passes 64 lanes along x (coalesced);
// measured on lavapipe, where other shapes were within noise or slower.
const KernelDecl conv_rows{"conv_rows", celkit_spirv_conv_rows, {B, B, B}, sizeof(FilterPush), {8, 8, 1}};
const KernelDecl conv_cols{"conv_cols", celkit_spirv_conv_cols, {B, B, B}, sizeof(FilterPush), {64, 1, 1}};
const KernelDecl conv_cols_wide{"conv_cols_wide", celkit_spirv_conv_cols_wide, {B, B, B}, sizeof(FilterPush), {64, 1, 1}};
const KernelDecl log_rows{"log_rows", celkit_spirv_log_rows, {B, B, B, B}, sizeof(FilterPush), {8, 8, 1}};
const KernelDecl log_cols{"log_cols", celkit_spirv_log_cols, {B, B, B, B}, sizeof(FilterPush), {64, 1, 1}};
const KernelDecl log_cols_wide{"log_cols_wide", celkit_spirv_log_cols_wide, {B, B, B, B}, sizeof(FilterPush), {64, 1, 1}};
const KernelDecl upsample4x{"upsample4x", celkit_spirv_upsample4x, {B, B}, sizeof(UpsamplePush), {16, 4, 1}};
const KernelDecl log4x_rows{"log4x_rows", celkit_spirv_log4x_rows, {B, B, B, B}, sizeof(Log4xRowsPush), {8, 8, 1}};
const KernelDecl log4x_cols{"log4x_cols", celkit_spirv_log4x_cols, {B, B, B, B}, sizeof(Log4xColsPush), {64, 1, 1}};
const KernelDecl log4x_cols_wide{"log4x_cols_wide", celkit_spirv_log4x_cols_wide, {B, B, B, B}, sizeof(Log4xColsPush),
                                 {64, 1, 1}};
const KernelDecl log_negative_mask{"log_negative_mask", celkit_spirv_log_negative_mask, {B, B}, sizeof(MaskPush), {64, 1, 1}};


const KernelDecl segment_outline_inputs{"segment_outline_inputs", celkit_spirv_segment_outline_inputs, {B, B, B, B},
                                      sizeof(SegmentInputsPush), {64, 1, 1}};
const KernelDecl copy_vec4{"copy_vec4", celkit_spirv_copy_vec4, {B, B}, sizeof(CopyPush), {64, 1, 1}};
const KernelDecl fma_vec4{"fma_vec4", celkit_spirv_fma_vec4, {B}, sizeof(FmaPush), {64, 1, 1}};

// Distance passes: one lane per column / row (sequential scans along it), 64 lanes per group; JFA and
// the signed combination one lane per pixel, 8 x 8.
const KernelDecl distance_columns{"distance_columns", celkit_spirv_distance_columns, {B, B}, sizeof(DistancePush), {64, 1, 1}};
const KernelDecl distance_rows{"distance_rows", celkit_spirv_distance_rows, {B, B, B, B, B}, sizeof(DistancePush), {64, 1, 1}};
const KernelDecl distance_jfa{"distance_jfa", celkit_spirv_distance_jfa, {B, B, B, B, B}, sizeof(JfaPush), {8, 8, 1}};
const KernelDecl distance_signed{"distance_signed", celkit_spirv_distance_signed, {B, B, B, B, B}, sizeof(DistancePush), {8, 8, 1}};


// Texture sampling: 8 x 8 lanes of kTextureSampleBlock pixels each, a 32 x 8 tile (on lavapipe within
// noise of 16 x 4 and of 4-row column blocks; blocks of 8 pixels were slower).
const KernelDecl texture_sample{"texture_sample", celkit_spirv_texture_sample,
                                {BindingKind::sampled_image, B, B, B}, sizeof(TextureSamplePush), {8, 8, 1}};

// Compositing: one lane per pixel, 8 x 8.
const KernelDecl composite{"composite", celkit_spirv_composite, {BindingKind::sampled_image, B, B, B, B, B, B, B, B, B, B, B},
                           sizeof(CompositePush), {8, 8, 1}};
const KernelDecl normals_complete{"normals_complete", celkit_spirv_normals_complete, {B, B, B, B}, sizeof(SurfacePush), {8, 8, 1}};
const KernelDecl rounding_weights{"rounding_weights", celkit_spirv_rounding_weights, {B, B, B, B, B}, sizeof(SurfacePush), {8, 8, 1}};
const KernelDecl compose_coords{"compose_coords", celkit_spirv_compose_coords, {B, B, B, B, B}, sizeof(SurfacePush), {8, 8, 1}};
const KernelDecl pack_rgba8{"pack_rgba8", celkit_spirv_pack_rgba8, {B, BindingKind::storage_image}, sizeof(PackPush), {8, 8, 1}};
const KernelDecl pack_labels{"pack_labels", celkit_spirv_pack_labels, {B, BindingKind::storage_image}, 16, {8, 8, 1}};
const KernelDecl morph_over{"morph_over", celkit_spirv_morph_over, {B, B, B}, sizeof(MorphPush), {8, 8, 1}};

// Registration: block matching one workgroup of 64 lanes per cell (LANES in registration_match.comp),
// the empty-cell fill and the movement sum one workgroup of 256 (LANES in registration_movement.comp),
// per-cell and per-corner passes 64 lanes along x, the dense deformation 8 x 8 pixels.
const KernelDecl registration_match{"registration_match", celkit_spirv_registration_match, {B, B, B, B, B, B},
                                    sizeof(RegistrationPush), {64, 1, 1}};
const KernelDecl registration_fill{"registration_fill", celkit_spirv_registration_fill, {B, B, B, B, B},
                                   sizeof(RegistrationPush), {256, 1, 1}};
const KernelDecl registration_fit{"registration_fit", celkit_spirv_registration_fit, {B, B, B, B, B},
                                  sizeof(RegistrationPush), {64, 1, 1}};
const KernelDecl registration_corners{"registration_corners", celkit_spirv_registration_corners,
                                      {B, B, B, B, B, B, B, B, B}, sizeof(RegistrationPush), {64, 1, 1}};
const KernelDecl registration_movement{"registration_movement", celkit_spirv_registration_movement, {B, B},
                                       sizeof(RegistrationPush), {256, 1, 1}};
const KernelDecl registration_deform{"registration_deform", celkit_spirv_registration_deform, {B, B, B, B, B},
                                     sizeof(RegistrationPush), {8, 8, 1}};

}  // namespace celkit::gpu::kernels
