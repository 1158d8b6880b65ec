// Kernel declarations with their embedded SPIR-V (see kernels.hpp).
#include "celkit/gpu/kernels.hpp"

#include "celkit/shaders/conv_cols.spv.h"
#include "celkit/shaders/conv_rows.spv.h"
#include "celkit/shaders/log_cols.spv.h"
#include "celkit/shaders/log_negative_mask.spv.h"
#include "celkit/shaders/log_rows.spv.h"
#include "celkit/shaders/upsample4x.spv.h"

namespace celkit::gpu::kernels {

namespace {
constexpr BindingKind B = BindingKind::storage_buffer;
}

// Filter passes: rows passes 8x8 (x lanes each own 16 outputs, so a 64-wide row of groups would span
// 1024 pixels and leave lanes idle on narrow images), column passes 64 lanes along x (coalesced);
// measured on lavapipe, where other shapes were within noise or slower.
const KernelDecl conv_rows{"conv_rows", celkit_spirv_conv_rows, {B, B, B}, sizeof(FilterPush), {8, 8, 1}};
const KernelDecl conv_cols{"conv_cols", celkit_spirv_conv_cols, {B, B, B}, sizeof(FilterPush), {64, 1, 1}};
const KernelDecl log_rows{"log_rows", celkit_spirv_log_rows, {B, B, B, B}, sizeof(FilterPush), {8, 8, 1}};
const KernelDecl log_cols{"log_cols", celkit_spirv_log_cols, {B, B, B, B}, sizeof(FilterPush), {64, 1, 1}};
const KernelDecl upsample4x{"upsample4x", celkit_spirv_upsample4x, {B, B}, sizeof(UpsamplePush), {16, 4, 1}};
const KernelDecl log_negative_mask{"log_negative_mask", celkit_spirv_log_negative_mask, {B, B}, sizeof(MaskPush), {64, 1, 1}};

}  // namespace celkit::gpu::kernels
