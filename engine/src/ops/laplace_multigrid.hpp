// The GPU multigrid hierarchy of one Laplace operator (a level-0 box of kinds and edge weights) and
// the V-cycle that preconditions the conjugate gradients (laplace_gpu.cpp). Black-box multigrid
// (Dendy 1982): coarse cells at the even-even fine cells, operator-dependent prolongation that follows
// cuts and Dirichlet pixels (laplace_pweights*.comp), Galerkin coarse operators P^T A P (nine-point
// below level 0), red-black Gauss-Seidel on level 0 and four-colour Gauss-Seidel on the coarse levels,
// and an exact dense solve on the coarsest level (at most kCoarseCells cells).
//
// Measured on the cartoon domain of `celkit bench laplace` (a CPU model of this cycle, fp64): 6 cycles
// to 1e-5 at 720x576, 1440x1152 and 2048x2048 with 2 + 2 sweeps; the aggregation hierarchy it replaces
// took 8, 8 and 12. Without the connection test of laplace_pweights9.comp a square with a circular cut
// took 53 cycles instead of 5.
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

gpu::Buffer make_buffer(gpu::Context& context, VkDeviceSize bytes);

// Workgroups of a quad kernel over a grid (kBlock quads of a row per lane).
std::array<std::uint32_t, 3> quad_groups(const gpu::KernelDecl& decl, const Grid& g);
// Workgroups of a cell kernel over a grid's padded cells (padded = true) or its cells.
std::array<std::uint32_t, 3> cell_groups(const gpu::KernelDecl& decl, const Grid& g, bool padded);

// Records a dispatch of a kernel with the push-constant type it is declared with.
template <typename Push>
void run(gpu::Recorder& rec, const Kernel<Push>& kernel, std::initializer_list<gpu::Binding> bindings,
         const typename Kernel<Push>::push_type& push, std::array<std::uint32_t, 3> groups, const char* name)
{
    rec.dispatch(kernel.decl, bindings, push, groups, name);
}

class Multigrid {
public:
    // Allocates every level for a level-0 grid of `grid` and `channels` right-hand sides.
    Multigrid(gpu::Context& context, Grid grid, int channels, int pre_smooth, int post_smooth);

    const Grid& grid() const { return levels_[0].grid; }
    int channels() const { return channels_; }
    int levels() const { return static_cast<int>(levels_.size()); }

    // Prolongation weights, Galerkin operators and the coarsest factor, from level 0's packed words
    // (laplace_pack.comp).
    void record_setup(gpu::Recorder& rec, const gpu::Buffer& coef) const;
    // z = M r, one V-cycle from z = 0 (r, z: level-0 vectors; scratch: a level-0 vector it may
    // overwrite); the last half-sweep leaves the partial sums of r.r and r.z in `partials`.
    void record_vcycle(gpu::Recorder& rec, const gpu::Buffer& coef, const gpu::Buffer& r, const gpu::Buffer& z,
                       const gpu::Buffer& scratch, const gpu::Buffer& partials) const;

    GridPush push(int level, int mode = 0, int param = 0, float fparam = 0.0f) const;

private:
    struct Level {
        Grid grid;
        gpu::Buffer a9;        // coarse levels: the nine-point operator (laplace_stencil9.glsl)
        gpu::Buffer pw;        // prolongation weights from the next level into this one (not the coarsest)
        gpu::Buffer b, x, s;   // coarse levels: right-hand side, solution, residual (not the coarsest)
    };
    void smooth9(gpu::Recorder& rec, int level, bool first, bool reverse, int sweeps) const;

    gpu::Context& context_;
    int channels_;
    int pre_smooth_, post_smooth_;
    gpu::Buffer factor_;  // the coarsest level's Cholesky factor
    std::vector<Level> levels_;
};

}  // namespace celkit::ops::laplace
