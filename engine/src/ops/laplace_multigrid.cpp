// The multigrid hierarchy and V-cycle of the GPU Laplace solver (laplace_multigrid.hpp).
#include "laplace_multigrid.hpp"

#include <algorithm>

#include "celkit/gpu/context.hpp"

namespace celkit::ops::laplace {

using gpu::Access;
using gpu::Binding;

std::array<std::uint32_t, 3> quad_groups(const gpu::KernelDecl& decl, const Grid& g)
{
    return gpu::groups_for(decl, static_cast<std::uint32_t>(g.quads_per_row()), static_cast<std::uint32_t>(g.height), 1,
                           {kBlock, 1, 1});
}

std::array<std::uint32_t, 3> quad_lane_groups(const gpu::KernelDecl& decl, const Grid& g, int rows)
{
    return gpu::groups_for(decl, static_cast<std::uint32_t>(g.quads_per_row()), static_cast<std::uint32_t>(rows));
}

bool pipe_supported(const gpu::Context& context)
{
    const auto& caps = context.caps();
    return caps.subgroup_shuffle_relative && caps.subgroup_size >= 8 && caps.subgroup_size <= kPipeLanes;
}

PipeShape pipe_shape(const gpu::Context& context, const Grid& grid, int halo_quads)
{
    const std::uint32_t s = context.caps().subgroup_size;
    const std::uint32_t quads =
        (kPipeLanes / s) * (s - 2 * static_cast<std::uint32_t>(halo_quads));  // owned per workgroup
    PipeShape p;
    // Rows per workgroup: the halo rows (8 of the 3 kernels' windows) against parallelism (DeviceQuirks).
    p.rows = static_cast<int>(context.caps().quirks.pipe_rows);
    p.groups = {(static_cast<std::uint32_t>(grid.quads_per_row()) + quads - 1) / quads,
                (static_cast<std::uint32_t>(grid.height) + static_cast<std::uint32_t>(p.rows) - 1) /
                    static_cast<std::uint32_t>(p.rows),
                1};
    return p;
}

Multigrid::Multigrid(gpu::Context& context, Grid grid, int channels)
    : channels_(channels), pipe_(pipe_shape(context, grid, 1))
{
    const auto ch = static_cast<VkDeviceSize>(channels);
    // Level 0, then halve until the coarsest fits the dense solve; always one coarse level at least,
    // so the coarsest is a nine-point level.
    levels_.push_back({grid, {}, {}, {}, {}, {}, {}});
    do {
        grid = grid.coarser();
        Level& l = levels_.emplace_back();
        l.grid = grid;
        l.a9 = gpu::storage_buffer(context, grid.plane_quads() * 16 * 5);
        l.b = gpu::storage_buffer(context, grid.plane_quads() * 16 * ch);
        l.x = gpu::storage_buffer(context, grid.plane_quads() * 16 * ch);
    } while (static_cast<long long>(grid.width) * grid.height > kCoarseCells);
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        Level& level = levels_[l];
        level.pw = gpu::storage_buffer(context, level.grid.plane_cells() * 8);
        if (l > 0) {
            level.x_pre = gpu::storage_buffer(context, level.grid.plane_quads() * 16 * ch);
            level.pipe = pipe_shape(context, level.grid, LAPLACE_COARSE_SWEEPS);
        }
    }
    factor_ = gpu::storage_buffer(context, VkDeviceSize{kCoarseCells} * kCoarseCells * sizeof(float));
    subgroup_ = context.caps().subgroup_size;
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        Level& level = levels_[l];
        const PipeShape& shape = l == 0 ? pipe_ : level.pipe;
        level.segments_per_row = shape.groups[0] * (kPipeLanes / subgroup_);
        level.active = gpu::storage_buffer(context, VkDeviceSize{level.segments_per_row} * shape.groups[1] * 4);
    }
}

void Multigrid::record_active(gpu::Recorder& rec, std::size_t l, const gpu::Buffer& words) const
{
    const Level& level = levels_[l];
    const PipeShape& shape = l == 0 ? pipe_ : level.pipe;
    // The rows a segment loads beyond its own: level 0's way down reaches 5 above (laplace_pre0.glsl),
    // a coarse level's HALO_ROWS + 1 (laplace_pipe9.glsl).
    const int halo_quads = l == 0 ? 1 : LAPLACE_COARSE_SWEEPS, halo_rows = l == 0 ? 5 : 4 * LAPLACE_COARSE_SWEEPS + 1;
    const GridPush p{level.grid.width,
                     level.grid.height,
                     halo_quads,
                     static_cast<std::int32_t>(subgroup_),
                     static_cast<std::int32_t>(level.segments_per_row),
                     halo_rows,
                     shape.rows,
                     l == 0 ? 0.0f : 1.0f};
    run(rec, laplace::active, {Binding::buffer(words, Access::read), Binding::buffer(level.active, Access::write)}, p,
        gpu::groups_for(laplace::active.decl, level.segments_per_row * shape.groups[1]), "mg_setup_active");
}

GridPush Multigrid::push(int level, int mode, int param, float fparam) const
{
    const Grid& g = levels_[static_cast<std::size_t>(level)].grid;
    const Grid c = static_cast<std::size_t>(level) + 1 < levels_.size()
                       ? levels_[static_cast<std::size_t>(level) + 1].grid
                       : Grid{};
    return {g.width, g.height, channels_, mode, c.width, c.height, param, fparam};
}

void Multigrid::record_setup(gpu::Recorder& rec, const gpu::Buffer& coef) const
{
    record_active(rec, 0, coef);
    // Padding cells of the coarse vectors are read (times 0) but never written by the level kernels.
    for (std::size_t l = 1; l < levels_.size(); ++l)
        for (const gpu::Buffer* b : {&levels_[l].b, &levels_[l].x, &levels_[l].x_pre})
            if (b->handle()) rec.fill(*b, 0);
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        const Level& fine = levels_[l];
        const Level& coarse = levels_[l + 1];
        const int li = static_cast<int>(l);
        // Edge points first, then the centres that average them.
        for (PWeightsMode mode : {PWeightsMode::edges, PWeightsMode::centres}) {
            const auto m = static_cast<int>(mode);
            // The centres are on the odd rows only.
            const int rows = mode == PWeightsMode::centres ? std::max(fine.grid.height / 2, 1) : fine.grid.height;
            const Kernel<GridPush>& pweights = l == 0 ? pweights0 : pweights9;
            run(rec, pweights,
                {Binding::buffer(l == 0 ? coef : fine.a9, Access::read), Binding::buffer(fine.pw, Access::read_write)},
                push(li, m), quad_lane_groups(pweights.decl, fine.grid, rows), "mg_setup_pweights");
        }
        const Kernel<GridPush>& galerkin = l == 0 ? galerkin0 : galerkin9;
        run(rec, galerkin,
            {Binding::buffer(l == 0 ? coef : fine.a9, Access::read), Binding::buffer(fine.pw, Access::read),
             Binding::buffer(coarse.a9, Access::write)},
            push(li), quad_lane_groups(galerkin.decl, coarse.grid, coarse.grid.height), "mg_setup_galerkin");
    }
    for (std::size_t l = 1; l + 1 < levels_.size(); ++l) record_active(rec, l, levels_[l].a9);
    const Level& last = levels_.back();
    run(rec, coarse_solve,
        {Binding::buffer(last.a9, Access::read), Binding::buffer(factor_, Access::write),
         Binding::buffer(last.b, Access::read), Binding::buffer(last.x, Access::write)},
        push(levels() - 1, 0), {1, 1, 1}, "mg_setup_factor");
}

std::vector<std::array<std::uint32_t, 3>> Multigrid::shapes() const
{
    std::vector<std::array<std::uint32_t, 3>> s{pipe_.groups, {1, 1, 1}};
    for (std::size_t l = 1; l + 1 < levels_.size(); ++l) s.push_back(levels_[l].pipe.groups);
    return s;
}

void Multigrid::record_vcycle(gpu::Recorder& rec, const gpu::Buffer& coef, const Vectors& v, bool fold,
                              const gpu::Buffer* args) const
{
    const Level& l0 = levels_[0];
    const Level& l1 = levels_[1];
    const bool c4 = channels_ > 2;
    const gpu::Buffer& r = fold ? v.r_out : v.r_in;
    run_groups(rec, c4 ? pre0_c4 : pre0,
               {Binding::buffer(coef, Access::read), Binding::buffer(v.state, Access::read),
                Binding::buffer(v.r_in, Access::read), Binding::buffer(v.p, Access::read),
                Binding::buffer(v.r_out, Access::write), Binding::buffer(v.z_pre, Access::write),
                Binding::buffer(l1.b, Access::write), Binding::buffer(l0.active, Access::read)},
               push(0, fold ? kPipeFold : 0, pipe_.rows), groups(args, 0, pipe_.groups), "mg_pre_l0");
    record_coarse(rec, args);
    run_groups(
        rec, c4 ? post0_c4 : post0,
        {Binding::buffer(coef, Access::read), Binding::buffer(r, Access::read), Binding::buffer(v.z_pre, Access::read),
         Binding::buffer(l0.pw, Access::read), Binding::buffer(l1.x, Access::read), Binding::buffer(v.z, Access::write),
         Binding::buffer(v.partials, Access::write), Binding::buffer(l0.active, Access::read)},
        push(0, 0, pipe_.rows), groups(args, 0, pipe_.groups), "mg_post_l0");
}

// Levels 1 .. L-1, from level 1's right-hand side to its correction x: per level one dispatch down
// (two sweeps, residual, restriction) and one up (prolongation, two sweeps), the coarsest solved.
void Multigrid::record_coarse(gpu::Recorder& rec, const gpu::Buffer* args) const
{
    const std::size_t last = levels_.size() - 1;
    const bool c4 = channels_ > 2;
    for (std::size_t l = 1; l < last; ++l) {
        const Level& fine = levels_[l];
        run_groups(rec, c4 ? pre9_c4 : pre9,
                   {Binding::buffer(fine.a9, Access::read), Binding::buffer(fine.b, Access::read),
                    Binding::buffer(fine.x_pre, Access::write), Binding::buffer(fine.pw, Access::read),
                    Binding::buffer(levels_[l + 1].b, Access::write), Binding::buffer(fine.active, Access::read)},
                   push(static_cast<int>(l), 0, fine.pipe.rows),
                   groups(args, 1 + static_cast<int>(l), fine.pipe.groups), "mg_pre");
    }
    const Level& coarsest = levels_[last];
    run_groups(rec, coarse_solve,
               {Binding::buffer(coarsest.a9, Access::read), Binding::buffer(factor_, Access::read),
                Binding::buffer(coarsest.b, Access::read), Binding::buffer(coarsest.x, Access::write)},
               push(static_cast<int>(last), 1), groups(args, 1, {1, 1, 1}), "mg_coarse_solve");
    for (std::size_t l = last - 1; l >= 1; --l) {
        const Level& fine = levels_[l];
        run_groups(rec, c4 ? post9_c4 : post9,
                   {Binding::buffer(fine.a9, Access::read), Binding::buffer(fine.b, Access::read),
                    Binding::buffer(fine.x_pre, Access::read), Binding::buffer(fine.pw, Access::read),
                    Binding::buffer(levels_[l + 1].x, Access::read), Binding::buffer(fine.x, Access::write),
                    Binding::buffer(fine.active, Access::read)},
                   push(static_cast<int>(l), 0, fine.pipe.rows),
                   groups(args, 1 + static_cast<int>(l), fine.pipe.groups), "mg_post");
    }
}

}  // namespace celkit::ops::laplace
