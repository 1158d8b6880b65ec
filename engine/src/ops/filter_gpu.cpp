// The GPU filter passes' kernel declarations with their embedded SPIR-V (filter_gpu.hpp).
#include "filter_gpu.hpp"

#include "celkit/shaders/conv_cols.spv.h"
#include "celkit/shaders/conv_cols_wide.spv.h"
#include "celkit/shaders/conv_rows.spv.h"
#include "celkit/shaders/log4x_cols.spv.h"
#include "celkit/shaders/log4x_cols_wide.spv.h"
#include "celkit/shaders/log4x_rows.spv.h"
#include "celkit/shaders/log_cols.spv.h"
#include "celkit/shaders/log_cols_wide.spv.h"
#include "celkit/shaders/log_negative_mask.spv.h"
#include "celkit/shaders/log_rows.spv.h"
#include "celkit/shaders/upsample4x.spv.h"

namespace celkit::ops::filter_gpu {

namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
}

// Filter passes: rows passes 8x8 (x lanes each own 32 outputs, so a 64-wide row of groups would span
// 2048 pixels and leave lanes idle on narrow images), column passes 64 lanes along x (coalesced);
// measured on lavapipe, where other shapes were within noise or slower.
const FilterKernel conv_rows{"conv_rows", celkit_spirv_conv_rows, {B, B, B}, {8, 8, 1}};
const FilterKernel conv_cols{"conv_cols", celkit_spirv_conv_cols, {B, B, B}, {64, 1, 1}};
const FilterKernel conv_cols_wide{"conv_cols_wide", celkit_spirv_conv_cols_wide, {B, B, B}, {64, 1, 1}};
const FilterKernel log_rows{"log_rows", celkit_spirv_log_rows, {B, B, B, B}, {8, 8, 1}};
const FilterKernel log_cols{"log_cols", celkit_spirv_log_cols, {B, B, B, B}, {64, 1, 1}};
const FilterKernel log_cols_wide{"log_cols_wide", celkit_spirv_log_cols_wide, {B, B, B, B}, {64, 1, 1}};
const gpu::TypedKernel<UpsamplePush> upsample4x{"upsample4x", celkit_spirv_upsample4x, {B, B}, {16, 4, 1}};
const gpu::TypedKernel<Log4xRowsPush> log4x_rows{"log4x_rows", celkit_spirv_log4x_rows, {B, B, B, B}, {8, 8, 1}};
const gpu::TypedKernel<Log4xColsPush> log4x_cols{"log4x_cols", celkit_spirv_log4x_cols, {B, B, B, B}, {64, 1, 1}};
const gpu::TypedKernel<Log4xColsPush> log4x_cols_wide{"log4x_cols_wide", celkit_spirv_log4x_cols_wide, {B, B, B, B}, {64, 1, 1}};
const gpu::TypedKernel<MaskPush> log_negative_mask{"log_negative_mask", celkit_spirv_log_negative_mask, {B, B}, {64, 1, 1}};

}  // namespace celkit::ops::filter_gpu
