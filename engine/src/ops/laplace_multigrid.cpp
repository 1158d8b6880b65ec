// The multigrid hierarchy and V-cycle of the GPU Laplace solver (laplace_multigrid.hpp).
#include "laplace_multigrid.hpp"

#include <algorithm>

#include "celkit/gpu/context.hpp"

namespace celkit::ops::laplace {

using gpu::Access;
using gpu::Binding;

gpu::Buffer make_buffer(gpu::Context& context, VkDeviceSize bytes)
{
    constexpr VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    return gpu::Buffer(context, std::max<VkDeviceSize>(bytes, 16), usage, gpu::MemoryUsage::device_local);
}

std::array<std::uint32_t, 3> quad_groups(const gpu::KernelDecl& decl, const Grid& g)
{
    return gpu::groups_for(decl, static_cast<std::uint32_t>(g.quads_per_row()), static_cast<std::uint32_t>(g.height), 1,
                           {kBlock, 1, 1});
}

std::array<std::uint32_t, 3> cell_groups(const gpu::KernelDecl& decl, const Grid& g, bool padded)
{
    const int w = padded ? 4 * g.quads_per_row() : g.width;
    return gpu::groups_for(decl, static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(g.height));
}

Multigrid::Multigrid(gpu::Context& context, Grid grid, int channels, int pre_smooth, int post_smooth)
    : context_(context), channels_(channels), pre_smooth_(std::max(1, pre_smooth)), post_smooth_(std::max(1, post_smooth))
{
    const auto ch = static_cast<VkDeviceSize>(channels);
    // Level 0, then halve until the coarsest fits the dense solve; always one coarse level at least,
    // so the coarsest is a nine-point level.
    levels_.push_back({grid, {}, {}, {}, {}, {}});
    do {
        grid = grid.coarser();
        Level& l = levels_.emplace_back();
        l.grid = grid;
        l.a9 = make_buffer(context, grid.plane_quads() * 16 * 5);
        l.b = make_buffer(context, grid.plane_quads() * 16 * ch);
        l.x = make_buffer(context, grid.plane_quads() * 16 * ch);
    } while (static_cast<long long>(grid.width) * grid.height > kCoarseCells);
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        levels_[l].pw = make_buffer(context, levels_[l].grid.plane_cells() * 8);
        if (l > 0) levels_[l].s = make_buffer(context, levels_[l].grid.plane_quads() * 16 * ch);
    }
    factor_ = make_buffer(context, VkDeviceSize{kCoarseCells} * kCoarseCells * sizeof(float));
}

GridPush Multigrid::push(int level, int mode, int param, float fparam) const
{
    const Grid& g = levels_[static_cast<std::size_t>(level)].grid;
    const Grid c = static_cast<std::size_t>(level) + 1 < levels_.size() ? levels_[static_cast<std::size_t>(level) + 1].grid
                                                                         : Grid{};
    return {g.width, g.height, channels_, mode, c.width, c.height, param, fparam};
}

void Multigrid::record_setup(gpu::Recorder& rec, const gpu::Buffer& coef) const
{
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
        const Level& fine = levels_[l];
        const Level& coarse = levels_[l + 1];
        const int li = static_cast<int>(l);
        // Edge points first, then the centres that average them.
        for (PWeightsMode mode : {PWeightsMode::edges, PWeightsMode::centres}) {
            const auto m = static_cast<int>(mode);
            if (l == 0)
                run(rec, pweights0, {Binding::buffer(coef, Access::read), Binding::buffer(fine.pw, Access::read_write)},
                    push(li, m), cell_groups(pweights0.decl, fine.grid, true), "mg_setup_pweights");
            else
                run(rec, pweights9, {Binding::buffer(fine.a9, Access::read), Binding::buffer(fine.pw, Access::read_write)},
                    push(li, m), cell_groups(pweights9.decl, fine.grid, true), "mg_setup_pweights");
        }
        const Kernel<GridPush>& galerkin = l == 0 ? galerkin0 : galerkin9;
        run(rec, galerkin,
            {Binding::buffer(l == 0 ? coef : fine.a9, Access::read), Binding::buffer(fine.pw, Access::read),
             Binding::buffer(coarse.a9, Access::write)},
            push(li), cell_groups(galerkin.decl, coarse.grid, true), "mg_setup_galerkin");
    }
    const Level& last = levels_.back();
    run(rec, coarse,
        {Binding::buffer(last.a9, Access::read), Binding::buffer(factor_, Access::write),
         Binding::buffer(last.b, Access::read), Binding::buffer(last.x, Access::write)},
        push(levels() - 1, 0), {1, 1, 1}, "mg_setup_factor");
}

// Colours 0..3 (reverse: 3..0) `sweeps` times; `first`: the first colour from x = 0.
void Multigrid::smooth9(gpu::Recorder& rec, int level, bool first, bool reverse, int sweeps) const
{
    const Level& l = levels_[static_cast<std::size_t>(level)];
    const Grid rows_half{l.grid.width, (l.grid.height + 1) / 2};  // a colour's rows
    for (int s = 0; s < sweeps; ++s)
        for (int k = 0; k < 4; ++k) {
            const int colour = reverse ? 3 - k : k;
            const bool from_zero = first && s == 0 && k == 0;
            const auto mode = static_cast<int>(from_zero ? SmoothMode::first : SmoothMode::sweep);
            run(rec, laplace::smooth9,
                {Binding::buffer(l.a9, Access::read), Binding::buffer(l.b, Access::read),
                 Binding::buffer(l.x, from_zero ? Access::write : Access::read_write)},
                push(level, mode, colour), quad_groups(laplace::smooth9.decl, from_zero ? l.grid : rows_half),
                "mg_smooth");
        }
}

void Multigrid::record_vcycle(gpu::Recorder& rec, const gpu::Buffer& coef, const gpu::Buffer& r, const gpu::Buffer& z,
                              const gpu::Buffer& scratch, const gpu::Buffer& partials) const
{
    const Level& l0 = levels_[0];
    const std::size_t last = levels_.size() - 1;
    auto smooth_l0 = [&](SmoothMode mode, int colour) {
        run(rec, smooth0,
            {Binding::buffer(coef, Access::read), Binding::buffer(r, Access::read),
             Binding::buffer(z, mode == SmoothMode::first ? Access::write : Access::read_write),
             Binding::buffer(partials, Access::write)},
            push(0, static_cast<int>(mode), colour), quad_groups(smooth0.decl, l0.grid), "mg_smooth_l0");
    };
    // Pre-smoothing: red from z = 0, then black, red, black...
    for (int s = 0; s < pre_smooth_; ++s) {
        smooth_l0(s == 0 ? SmoothMode::first : SmoothMode::sweep, 0);
        smooth_l0(SmoothMode::sweep, 1);
    }
    // The residual into the scratch vector, restricted.
    run(rec, residual0,
        {Binding::buffer(coef, Access::read), Binding::buffer(r, Access::read), Binding::buffer(z, Access::read),
         Binding::buffer(scratch, Access::write), Binding::buffer(partials, Access::write)},
        push(0, static_cast<int>(ResidualMode::plain), 1), quad_groups(residual0.decl, l0.grid), "mg_residual_l0");
    run(rec, restrict_,
        {Binding::buffer(scratch, Access::read), Binding::buffer(l0.pw, Access::read),
         Binding::buffer(levels_[1].b, Access::write)},
        push(0), cell_groups(restrict_.decl, levels_[1].grid, true), "mg_restrict");
    for (std::size_t l = 1; l < last; ++l) {
        const Level& fine = levels_[l];
        const int li = static_cast<int>(l);
        smooth9(rec, li, true, false, pre_smooth_);
        run(rec, residual9,
            {Binding::buffer(fine.a9, Access::read), Binding::buffer(fine.b, Access::read),
             Binding::buffer(fine.x, Access::read), Binding::buffer(fine.s, Access::write)},
            push(li), quad_groups(residual9.decl, fine.grid), "mg_residual");
        run(rec, restrict_,
            {Binding::buffer(fine.s, Access::read), Binding::buffer(fine.pw, Access::read),
             Binding::buffer(levels_[l + 1].b, Access::write)},
            push(li), cell_groups(restrict_.decl, levels_[l + 1].grid, true), "mg_restrict");
    }
    const Level& coarsest = levels_[last];
    run(rec, coarse,
        {Binding::buffer(coarsest.a9, Access::read), Binding::buffer(factor_, Access::read),
         Binding::buffer(coarsest.b, Access::read), Binding::buffer(coarsest.x, Access::write)},
        push(static_cast<int>(last), 1), {1, 1, 1}, "mg_coarse_solve");
    for (std::size_t l = last - 1; l >= 1; --l) {
        const Level& fine = levels_[l];
        const int li = static_cast<int>(l);
        run(rec, prolong,
            {Binding::buffer(fine.pw, Access::read), Binding::buffer(levels_[l + 1].x, Access::read),
             Binding::buffer(fine.x, Access::read_write)},
            push(li), cell_groups(prolong.decl, fine.grid, false), "mg_prolong");
        smooth9(rec, li, false, true, post_smooth_);
    }
    run(rec, prolong,
        {Binding::buffer(l0.pw, Access::read), Binding::buffer(levels_[1].x, Access::read),
         Binding::buffer(z, Access::read_write)},
        push(0), cell_groups(prolong.decl, l0.grid, false), "mg_prolong_l0");
    // Post-smoothing: black, red, ... (the adjoint order); the last red half-sweep sums r.r and r.z.
    for (int s = 0; s < post_smooth_; ++s) {
        smooth_l0(SmoothMode::sweep, 1);
        smooth_l0(s + 1 == post_smooth_ ? SmoothMode::sweep_dot : SmoothMode::sweep, 0);
    }
}

}  // namespace celkit::ops::laplace
