// The Laplace solver's kernel declarations with their embedded SPIR-V (laplace_kernels.hpp).
#include "laplace_kernels.hpp"

#include "celkit/shaders/laplace_active.spv.h"
#include "celkit/shaders/laplace_cg0.spv.h"
#include "celkit/shaders/laplace_cg0_c4.spv.h"
#include "celkit/shaders/laplace_coarse.spv.h"
#include "celkit/shaders/laplace_galerkin0.spv.h"
#include "celkit/shaders/laplace_galerkin9.spv.h"
#include "celkit/shaders/laplace_jacobi0.spv.h"
#include "celkit/shaders/laplace_pack.spv.h"
#include "celkit/shaders/laplace_post0.spv.h"
#include "celkit/shaders/laplace_post0_c4.spv.h"
#include "celkit/shaders/laplace_post9.spv.h"
#include "celkit/shaders/laplace_post9_c4.spv.h"
#include "celkit/shaders/laplace_pre0.spv.h"
#include "celkit/shaders/laplace_pre0_c4.spv.h"
#include "celkit/shaders/laplace_pre9.spv.h"
#include "celkit/shaders/laplace_pre9_c4.spv.h"
#include "celkit/shaders/laplace_pweights0.spv.h"
#include "celkit/shaders/laplace_pweights9.spv.h"
#include "celkit/shaders/laplace_refine.spv.h"
#include "celkit/shaders/laplace_residual0.spv.h"
#include "celkit/shaders/laplace_residual0_f64.spv.h"
#include "celkit/shaders/laplace_residual0_x64.spv.h"
#include "celkit/shaders/laplace_scalars.spv.h"
#include "celkit/shaders/laplace_unpad.spv.h"
#include "celkit/shaders/laplace_update.spv.h"

namespace celkit::ops::laplace {

namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
// Quad kernels: 8 x 8 lanes, each over kBlock quads of a row (a workgroup covers 128 x 8 cells; the
// dot-product kernels' workgroup sums assume at most 64 lanes, laplace_reduce.glsl). Cell kernels
// (setup): one padded cell per lane, 64 x 8 per workgroup (llvmpipe runs a workgroup as one task).
constexpr std::array<std::uint32_t, 3> kTile{8, 8, 1};
constexpr std::array<std::uint32_t, 3> kRow{64, 8, 1};
}  // namespace

const Kernel<GridPush> active{"laplace_active", celkit_spirv_laplace_active, {B, B}, {64, 1, 1}};
const gpu::Planar4Kernel<WindowPush> pack{"laplace_pack", celkit_spirv_laplace_pack, {B, B, B, B, B, B, B, B}};
const Kernel<GridPush> pweights0{"laplace_pweights0", celkit_spirv_laplace_pweights0, {B, B}, kRow};
const Kernel<GridPush> pweights9{"laplace_pweights9", celkit_spirv_laplace_pweights9, {B, B}, kRow};
const Kernel<GridPush> galerkin0{"laplace_galerkin0", celkit_spirv_laplace_galerkin0, {B, B, B}, kRow};
const Kernel<GridPush> galerkin9{"laplace_galerkin9", celkit_spirv_laplace_galerkin9, {B, B, B}, kRow};
const Kernel<GridPush> coarse_solve{
    "laplace_coarse", celkit_spirv_laplace_coarse, {B, B, B, B}, {static_cast<std::uint32_t>(kCoarseCells), 1, 1}};
constexpr std::array<std::uint32_t, 3> kPipe{kPipeLanes, 1, 1};
const Kernel<GridPush> pre0{"laplace_pre0", celkit_spirv_laplace_pre0, {B, B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> pre0_c4{"laplace_pre0_c4", celkit_spirv_laplace_pre0_c4, {B, B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> post0{"laplace_post0", celkit_spirv_laplace_post0, {B, B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> post0_c4{"laplace_post0_c4", celkit_spirv_laplace_post0_c4, {B, B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> cg0{"laplace_cg0", celkit_spirv_laplace_cg0, {B, B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> cg0_c4{"laplace_cg0_c4", celkit_spirv_laplace_cg0_c4, {B, B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> pre9{"laplace_pre9", celkit_spirv_laplace_pre9, {B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> pre9_c4{"laplace_pre9_c4", celkit_spirv_laplace_pre9_c4, {B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> post9{"laplace_post9", celkit_spirv_laplace_post9, {B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> post9_c4{"laplace_post9_c4", celkit_spirv_laplace_post9_c4, {B, B, B, B, B, B, B}, kPipe};
const Kernel<GridPush> residual0{"laplace_residual0", celkit_spirv_laplace_residual0, {B, B, B, B, B}, kTile};
const Kernel<GridPush> residual0_f64{
    "laplace_residual0_f64", celkit_spirv_laplace_residual0_f64, {B, B, B, B, B}, kTile};
const Kernel<GridPush> residual0_x64{
    "laplace_residual0_x64", celkit_spirv_laplace_residual0_x64, {B, B, B, B, B}, kTile};
const Kernel<GridPush> update{"laplace_update", celkit_spirv_laplace_update, {B, B, B, B}, kTile};
const Kernel<GridPush> refine{"laplace_refine", celkit_spirv_laplace_refine, {B, B, B}, kTile};
const Kernel<ScalarsPush> scalars{"laplace_scalars", celkit_spirv_laplace_scalars, {B, B, B}, {256, 1, 1}};
const Kernel<GridPush> jacobi0{"laplace_jacobi0", celkit_spirv_laplace_jacobi0, {B, B, B, B}, kTile};
const gpu::Planar4Kernel<WindowPush> unpad{"laplace_unpad", celkit_spirv_laplace_unpad, {B, B, B}};

}  // namespace celkit::ops::laplace
