// The GPU multigrid hierarchy of one Laplace operator (a level-0 box of kinds and edge weights) and
// the V-cycle that preconditions the conjugate gradients (laplace_gpu.cpp). Black-box multigrid
// (Dendy 1982): coarse cells at the even-even fine cells, operator-dependent prolongation that follows
// cuts and Dirichlet pixels (laplace_pweights*.comp), Galerkin coarse operators P^T A P (nine-point
// below level 0), red-black Gauss-Seidel on level 0 (3 half-sweeps down, 4 up) and two sweeps of
// four-colour Gauss-Seidel each way on the coarse levels, and an exact dense solve on the coarsest
// level (at most kCoarseCells cells). Every level's way down and way up is one dispatch.
//
// Measured on the cartoon domain of `celkit bench laplace` (a CPU model of this cycle, fp64): 6 cycles
// to 1e-5 at 720x576 and 2048x2048; the aggregation hierarchy it replaces took 8 and 12. Level 0 with
// 2 + 2 sweeps also gives 6; 1 + 1 gives 7 and 8, and 1 coarse sweep each way 7 at 2048x2048. Without
// the connection test of laplace_pweights9.comp a square with a circular cut took 53 cycles, not 5.
#pragma once

#include <cstdint>
#include <vector>

#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "laplace_kernels.hpp"

namespace celkit::ops::laplace {

// A level's grid and its padded layout (laplace_common.glsl).
struct Grid {
    int width = 0, height = 0;
    int quads_per_row() const { return (width + 3) / 4; }
    VkDeviceSize plane_quads() const { return VkDeviceSize(quads_per_row()) * VkDeviceSize(height); }
    VkDeviceSize plane_cells() const { return 4 * plane_quads(); }
    Grid coarser() const { return {(width + 1) / 2, (height + 1) / 2}; }
};

// Workgroups of a quad kernel over a grid (kBlock quads of a row per lane).
std::array<std::uint32_t, 3> quad_groups(const gpu::KernelDecl& decl, const Grid& g);
// Workgroups of a kernel with one quad per invocation over `rows` rows of a grid's quads (the setup kernels).
std::array<std::uint32_t, 3> quad_lane_groups(const gpu::KernelDecl& decl, const Grid& g, int rows);

// The dispatch of the level-0 pipe kernels (laplace_pipe0.glsl) on a device: rows per workgroup and
// workgroups; subgroups step by S - 2 quads.
struct PipeShape {
    int rows = 0;
    std::array<std::uint32_t, 3> groups{1, 1, 1};
    std::uint32_t group_count() const { return groups[0] * groups[1] * groups[2]; }
};
PipeShape pipe_shape(const gpu::Context& context, const Grid& grid, int halo_quads);
// Whether the device runs the pipe kernels (subgroups of 4 to 64 lanes with relative shuffles).
bool pipe_supported(const gpu::Context& context);

// Records a dispatch of a kernel with the push-constant type it is declared with.
template <typename Push>
void run(gpu::Recorder& rec, const Kernel<Push>& kernel, std::initializer_list<gpu::Binding> bindings,
         const typename Kernel<Push>::push_type& push, std::array<std::uint32_t, 3> groups, const char* name)
{
    rec.dispatch(kernel, bindings, push, groups, name);
}

// The workgroup counts of a dispatch: direct, or shape `shape` of an indirect-argument buffer
// (laplace_scalars.comp zeroes them once the iteration has converged).
struct Groups {
    std::array<std::uint32_t, 3> direct{1, 1, 1};
    const gpu::Buffer* args = nullptr;
    int shape = 0;
};

template <typename Push>
void run_groups(gpu::Recorder& rec, const Kernel<Push>& kernel, std::initializer_list<gpu::Binding> bindings,
                const typename Kernel<Push>::push_type& push, const Groups& g, const char* name)
{
    if (g.args)
        rec.dispatch_indirect(kernel, bindings, push, *g.args, VkDeviceSize(g.shape) * 12, name);
    else
        rec.dispatch(kernel, bindings, push, g.direct, name);
}

class Multigrid {
public:
    // Allocates every level for a level-0 grid of `grid` and `channels` right-hand sides.
    Multigrid(gpu::Context& context, Grid grid, int channels);

    const Grid& grid() const { return levels_[0].grid; }
    int channels() const { return channels_; }
    int levels() const { return static_cast<int>(levels_.size()); }

    // Prolongation weights, Galerkin operators and the coarsest factor, from level 0's packed words
    // (laplace_pack.comp).
    void record_setup(gpu::Recorder& rec, const gpu::Buffer& coef) const;
    // z = M r, one V-cycle from z = 0. Level 0 is two dispatches: pre0 (with `fold` first r_out = r_in -
    // alpha A p, the conjugate-gradient update; then three half-sweeps into z_pre and the restricted
    // residual) and post0 (the coarse correction and four half-sweeps into z, the partial sums of r.r
    // and r.z into `partials`); the coarse levels in between. r is r_out with `fold`, else r_in.
    struct Vectors {
        const gpu::Buffer &state, &r_in, &p, &r_out, &z_pre, &z, &partials;
    };
    // With `args`, every dispatch is indirect (shapes(): 0 level 0, 1 one workgroup, 2 + l - 1 coarse
    // level l).
    void record_vcycle(gpu::Recorder& rec, const gpu::Buffer& coef, const Vectors& v, bool fold,
                       const gpu::Buffer* args = nullptr) const;
    const PipeShape& pipe() const { return pipe_; }
    // What record_setup wrote, for the tests: level l's grid, its prolongation weights from level l + 1
    // (two packHalf2x16 words per padded cell; l + 1 < levels()) and, l >= 1, its nine-point operator.
    const Grid& level_grid(int l) const { return levels_[static_cast<std::size_t>(l)].grid; }
    const gpu::Buffer& prolongation(int l) const { return levels_[static_cast<std::size_t>(l)].pw; }
    const gpu::Buffer& operator9(int l) const { return levels_[static_cast<std::size_t>(l)].a9; }
    // Per level-0 segment whether it holds part of the domain (laplace_active.comp, written by
    // record_setup); the level-0 pipe kernels bind it (the coarse ones their level's).
    const gpu::Buffer& active0() const { return levels_[0].active; }
    std::vector<std::array<std::uint32_t, 3>> shapes() const;

    GridPush push(int level, int mode = 0, int param = 0, float fparam = 0.0f) const;

private:
    struct Level {
        Grid grid;
        gpu::Buffer a9;           // coarse levels: the nine-point operator (laplace_stencil9.glsl)
        gpu::Buffer pw;           // prolongation weights from the next level into this one (not the coarsest)
        gpu::Buffer b, x, x_pre;  // coarse levels: right-hand side, correction, and before the way up
        PipeShape pipe;           // coarse levels but the coarsest: the pipe kernels' dispatch
        gpu::Buffer active;  // but the coarsest: per segment of the pipe kernels, whether it holds part of the domain
        std::uint32_t segments_per_row = 0;
    };

    void record_coarse(gpu::Recorder& rec, const gpu::Buffer* args) const;
    // laplace_active.comp for level l, from its words (level 0) or operator (coarse levels).
    void record_active(gpu::Recorder& rec, std::size_t l, const gpu::Buffer& words) const;
    Groups groups(const gpu::Buffer* args, int shape, std::array<std::uint32_t, 3> direct) const
    {
        return {direct, args, shape};
    }

    int channels_;
    PipeShape pipe_;
    gpu::Buffer factor_;  // the coarsest level's Cholesky factor
    std::uint32_t subgroup_ = 0;
    std::vector<Level> levels_;
};

}  // namespace celkit::ops::laplace
