// GpuSolve's implementation (laplace_gpu_solve.hpp), shared by laplace_gpu_solve.cpp (the level-0
// setup, the cache, the copy out) and laplace_gpu_pcg.cpp (conjugate gradients, refinement, Jacobi).
// The conjugate-gradient scalars live in a GPU state buffer (laplace_scalars.comp), so iterations never
// wait on the host; the solver reads that buffer (144 bytes) after each chunk of iterations, through
// Recorder::flush(), to decide whether to record more.
#pragma once

#include "laplace_gpu_solve.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "celkit/core/hash.hpp"
#include "celkit/gpu/context.hpp"
#include "laplace_kernels.hpp"

namespace celkit::ops {

namespace lp = laplace;

using gpu::Access;
using gpu::Binding;
using gpu::Buffer;

class GpuSolve::Impl {
    static constexpr int kMaxOuter = 8;          // refinement steps; each usually gains several decades
    static constexpr double kInnerFloor = 1e-5;  // mixed precision: an inner fp32 solve reduces its residual by this
    static constexpr double kInnerMargin = 0.9;  // inner target below the requested tolerance: the true
                                                 // residual is a little above the recursively updated one

public:
    Impl(gpu::Recorder& rec, const Level0Source& source, const LaplaceParams& params, Box box,
         const gpu::GpuImage* initial, LaplaceGpuCache& cache, std::vector<gpu::PassTime>* times)
        : rec_(rec),
          context_(rec.context()),
          in_(source),
          params_(params),
          box_(box),
          device_initial_(initial),
          times_(times),
          c_(cache.impl()),
          channels_(source.channels)
    {
        const auto& caps = context_.caps();
        if (!caps.subgroup_arithmetic || !lp::pipe_supported(context_))
            throw Error(
                "laplace: the GPU solver needs subgroup arithmetic and relative shuffles in compute shaders, "
                "in subgroups of 4 to 64 lanes (" +
                caps.name + " has " + (caps.subgroup_arithmetic ? "" : "no arithmetic, ") +
                std::to_string(caps.subgroup_size) + " lanes)");
        mixed_ = params.method == LaplaceMethod::multigrid && params.tolerance < params.fp32_floor;
        if (mixed_ && !caps.shader_float64)
            throw InvalidArgument("laplace: tolerance " + std::to_string(params.tolerance) +
                                  " is below the fp32 floor (" + std::to_string(params.fp32_floor) + ") and " +
                                  caps.name + " has no shaderFloat64 for the mixed-precision path; ask for >= " +
                                  std::to_string(params.fp32_floor) + " or use the CPU backend");
        // The box's left edge on a multiple of 4 columns (the columns added hold none of the problem):
        // the pack and unpad kernels then move four pixels per access (window_aligned).
        box_.width += box_.x0 % 4;
        box_.x0 -= box_.x0 % 4;
        grid_ = {box_.width, box_.height};
        check_fits();
        prepare();
    }

    // Solves; the solution is left in the level-0 vector x (box layout, Dirichlet values in place).
    LaplaceReport run()
    {
        LaplaceReport report;
        report.method = params_.method;
        report.mixed_precision = mixed_;
        report.levels = c_.mg ? c_.mg->levels() : 1;
        if (params_.method == LaplaceMethod::jacobi)
            run_jacobi(report);
        else
            run_multigrid(report);
        return report;
    }

    // Records the solution's copy into a full-frame device image (free and Dirichlet pixels).
    void record_unpad(const gpu::GpuImage& solution)
    {
        const lp::WindowPush push{grid_.width, grid_.height, channels_, 0, box_.x0, box_.y0, in_.width, in_.height};
        lp::run(rec_, lp::unpad.pick(window_aligned()),
                {Binding::buffer(c_.coef, Access::read), Binding::buffer(c_.x, Access::read),
                 Binding::buffer(solution.buffer(), Access::read_write)},
                push, lp::unpad.groups(grid_.plane_cells()), "laplace_unpad");
    }

    // The solution read back, without the row padding (host mode: the box is the whole problem).
    ImageF download()
    {
        std::vector<float> padded(static_cast<std::size_t>(grid_.plane_cells()) * static_cast<std::size_t>(channels_));
        rec_.download(c_.x, std::as_writable_bytes(std::span<float>(padded)));
        flush();
        ImageF out(grid_.width, grid_.height, channels_);
        const auto pitch = static_cast<std::size_t>(4 * grid_.quads_per_row());
        const auto w = static_cast<std::size_t>(grid_.width), h = static_cast<std::size_t>(grid_.height);
        for (int c = 0; c < channels_; ++c)
            for (std::size_t y = 0; y < h; ++y)
                std::copy_n(padded.data() + (static_cast<std::size_t>(c) * h + y) * pitch, w,
                            out.plane(c).data() + y * w);
        return out;
    }

private:
    // The pack and unpad kernels' aligned variant: the box's rows start on whole vec4s of the input.
    bool window_aligned() const { return in_.width % 4 == 0 && box_.x0 % 4 == 0; }

    VkDeviceSize vector_bytes() const { return grid_.plane_quads() * 16 * static_cast<VkDeviceSize>(channels_); }

    void check_fits() const
    {
        const VkDeviceSize range = context_.caps().max_storage_buffer_range;
        const VkDeviceSize largest =
            std::max(grid_.plane_quads() * 16 * 5, mixed_ ? vector_bytes() * 2 : vector_bytes());
        if (largest > range)
            throw InvalidArgument("laplace: a " + std::to_string(grid_.width) + "x" + std::to_string(grid_.height) +
                                  "x" + std::to_string(channels_) + " solve needs " + std::to_string(largest >> 20) +
                                  " MiB buffers, over the device's maxStorageBufferRange of " +
                                  std::to_string(range >> 20) + " MiB (use the CPU backend)");
    }

    // The cache's level 0 for this problem: the same operator reuses the packed words and the hierarchy.
    void prepare()
    {
        std::uint64_t key = kFnvOffset;
        const std::int32_t shape[8] = {
            box_.x0, box_.y0, box_.width, box_.height, channels_, in_.width, static_cast<std::int32_t>(params_.method),
            0};
        key = hash_words(std::as_bytes(std::span<const std::int32_t>(shape)), key);
        if (in_.host) key = hash_words(std::as_bytes(in_.host->kind.data()), key);
        if (in_.weights || !in_.host)
            key = in_.key ? hash_words(std::as_bytes(std::span<const std::uint64_t>(&in_.key, 1)), key) : 0;
        else
            key = hash_words(std::as_bytes(in_.host->weights.data()), key);
        const bool layout_ok = c_.grid.width == grid_.width && c_.grid.height == grid_.height &&
                               c_.channels == channels_ && c_.method == params_.method && (!mixed_ || c_.mixed);
        if (!layout_ok) {
            // The old buffers may still be read by work recorded but not submitted: they go with it.
            const int setups = c_.setups;
            (void)rec_.transient<LaplaceGpuCache::Impl>(std::move(c_));
            c_ = LaplaceGpuCache::Impl{.setups = setups};
            c_.grid = grid_;
            c_.channels = channels_;
            c_.mixed = mixed_;
            c_.method = params_.method;
            const VkDeviceSize v = vector_bytes();
            c_.coef = gpu::storage_buffer(context_, grid_.plane_cells() * 4);
            for (Buffer* b : {&c_.x, &c_.r, &c_.z, &c_.e}) *b = gpu::storage_buffer(context_, v);
            if (params_.method == LaplaceMethod::multigrid)
                for (Buffer* b : {&c_.r2, &c_.z_pre, &c_.p, &c_.p2}) *b = gpu::storage_buffer(context_, v);
            if (mixed_) c_.x64 = gpu::storage_buffer(context_, v * 2);
            c_.state = gpu::storage_buffer(context_, sizeof(lp::State));
            c_.dummy = gpu::storage_buffer(context_, 16);
            if (params_.method == LaplaceMethod::multigrid)
                c_.mg = std::make_unique<lp::Multigrid>(context_, grid_, channels_);
            const auto g = lp::quad_groups(lp::residual0.decl, grid_);
            c_.groups0 = g[0] * g[1];
            c_.pipe_groups = c_.mg ? c_.mg->pipe().group_count() : 0;
            if (c_.mg) {
                const auto shapes = c_.mg->shapes();
                c_.shapes = static_cast<int>(shapes.size());
                std::vector<std::uint32_t> words;
                for (int half = 0; half < 2; ++half)
                    for (const auto& groups : shapes) words.insert(words.end(), groups.begin(), groups.end());
                c_.args = gpu::storage_buffer(context_, words.size() * sizeof(std::uint32_t),
                                              VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
                rec_.upload(c_.args, std::as_bytes(std::span<const std::uint32_t>(words)));
            }
            c_.partials = gpu::storage_buffer(context_, VkDeviceSize{std::max(c_.groups0, c_.pipe_groups)} * 2 * 16);
        }
        if (in_.has_rhs() && c_.g.size() < vector_bytes()) c_.g = gpu::storage_buffer(context_, vector_bytes());
        hit_ = layout_ok && c_.valid && key != 0 && key == c_.key;
        c_.valid = false;  // until the setup below has run
        c_.key = key;
    }

    void flush()
    {
        const std::vector<gpu::PassTime> t = rec_.flush();
        if (times_) times_->insert(times_->end(), t.begin(), t.end());
        if (setup_recorded_) c_.valid = true;
    }

    lp::GridPush push0(int mode = 0, int param = 0, float fparam = 0.0f) const
    {
        return {grid_.width, grid_.height, channels_, mode, 0, 0, param, fparam};
    }

public:
    // Level 0 from the problem (words unless cached; then the vectors), the hierarchy unless cached
    // (`solving`), and ||c||^2 for the relative residual: c is the residual of the solution with 0 at
    // free cells. Without `solving` only the packed level (the Dirichlet values), for a problem
    // without free pixels.
    void record_setup(bool solving = true)
    {
        const std::size_t count = static_cast<std::size_t>(in_.width) * static_cast<std::size_t>(in_.height);
        const lp::WindowPush base{grid_.width, grid_.height, channels_, 0, box_.x0, box_.y0, in_.width, in_.height};
        const Buffer* kind = &c_.dummy;
        const Buffer* weights = &c_.dummy;
        int flags = 0;
        const LaplaceProblem* host = in_.host;
        if (!hit_) {
            if (host) {
                kind = &rec_.transient<Buffer>(gpu::storage_buffer(context_, (count + 3) / 4 * 4));
                rec_.upload(*kind, std::as_bytes(host->kind.data()));
            } else {
                kind = in_.kinds;
            }
            if (in_.weights) {
                weights = in_.weights;
            } else if (host->weights.empty()) {
                flags |= static_cast<int>(lp::PackFlag::unit_weights);
            } else {
                weights = &rec_.transient<Buffer>(gpu::storage_buffer(context_, count * 2 * sizeof(float)));
                rec_.upload(*weights, std::as_bytes(host->weights.data()));
            }
            flags |= static_cast<int>(lp::PackFlag::coef);
        }
        const VkDeviceSize input_bytes = count * static_cast<std::size_t>(channels_) * sizeof(float);
        const Buffer* values = in_.values;
        if (host) {
            values = &rec_.transient<Buffer>(gpu::storage_buffer(context_, input_bytes));
            rec_.upload(*values, std::as_bytes(host->values.data()));
        }
        const Buffer* rhs = &c_.dummy;
        if (in_.has_rhs()) {
            rhs = &rec_.transient<Buffer>(gpu::storage_buffer(context_, input_bytes));
            rec_.upload(*rhs, std::as_bytes(host->rhs.data()));
            flags |= static_cast<int>(lp::PackFlag::rhs);
        }
        auto pack = [&](int mode, const Buffer& initial) {
            lp::WindowPush p = base;
            p.mode = mode;
            lp::run(rec_, lp::pack.pick(window_aligned()),
                    {Binding::buffer(*kind, Access::read), Binding::buffer(*weights, Access::read),
                     Binding::buffer(*values, Access::read), Binding::buffer(*rhs, Access::read),
                     Binding::buffer(initial, Access::read),
                     Binding::buffer(c_.coef,
                                     mode & static_cast<int>(lp::PackFlag::coef) ? Access::read_write : Access::read),
                     Binding::buffer(c_.x, Access::write), Binding::buffer(g(), Access::write)},
                    p, lp::pack.groups(grid_.plane_cells()), "laplace_pack");
        };
        const int vectors = static_cast<int>(lp::PackFlag::vectors);
        pack(flags | vectors, c_.dummy);
        if (!solving) return;  // c_.valid stays false: no hierarchy was built
        if (!hit_ && c_.mg) {
            // The pipe kernels skip the segments with no cell of the domain (laplace_active.comp), which
            // then hold what the vectors held before: zero them with each new operator.
            for (const Buffer* b : {&c_.r, &c_.r2, &c_.z_pre, &c_.z, &c_.p, &c_.p2})
                if (b->handle()) rec_.fill(*b, 0);
            c_.mg->record_setup(rec_, c_.coef);
        }
        // ||c||^2 from the solution with 0 at free cells (x as packed without an initial guess); without
        // an initial guess that residual is also the first one.
        residual(false);
        scalars(lp::ScalarsMode::cnorm);
        const Buffer* initial = nullptr;
        if (device_initial_) {
            initial = &device_initial_->buffer();
        } else if (params_.initial) {
            initial = &rec_.transient<Buffer>(gpu::storage_buffer(context_, input_bytes));
            rec_.upload(*initial, std::as_bytes(params_.initial->data()));
        }
        if (initial)
            pack((flags & static_cast<int>(lp::PackFlag::rhs)) | vectors | static_cast<int>(lp::PackFlag::initial),
                 *initial);
        if (mixed_) refine(lp::VectorMode::x64_copy);
        if (initial)
            record_true_residual(mixed_);
        else
            scalars(lp::ScalarsMode::rr0);
        r_cur_ = &c_.r;
        if (!hit_) ++c_.setups;
        setup_recorded_ = true;  // the cache is valid once this has run (flush())
    }

private:
    const Buffer& g() const { return in_.has_rhs() ? c_.g : c_.dummy; }

    // The scalars from partial sums of the level-0 quad kernels (`pipe`: of the pipe kernels); with
    // `indirect`, skipped once the iteration has converged.
    void scalars(lp::ScalarsMode mode, bool pipe = false, double tol = 0.0, double floor = 0.0, int max_iterations = 0,
                 bool indirect = false)
    {
        const lp::ScalarsPush p{static_cast<int>(mode),
                                static_cast<std::int32_t>(pipe ? c_.pipe_groups : c_.groups0),
                                channels_,
                                max_iterations,
                                static_cast<float>(tol * tol),
                                static_cast<float>(floor * floor),
                                c_.shapes,
                                0};
        const Buffer& args = c_.args.handle() ? c_.args : c_.dummy;
        lp::run_groups(rec_, lp::scalars,
                       {Binding::buffer(c_.partials, Access::read), Binding::buffer(c_.state, Access::read_write),
                        Binding::buffer(args, Access::read_write)},
                       p, lp::Groups{{1, 1, 1}, indirect ? &c_.args : nullptr, 1}, "laplace_scalars");
    }

    // r = g - A x with ||r||^2 in the partials: the true residual of the solution (of x64 in mixed
    // precision), in fp64 arithmetic where the device has it.
    void residual(bool of_x64)
    {
        const bool f64 = context_.caps().shader_float64;
        const lp::Kernel<lp::GridPush>& k = of_x64 ? lp::residual0_x64 : f64 ? lp::residual0_f64 : lp::residual0;
        lp::run(rec_, k,
                {Binding::buffer(c_.coef, Access::read), Binding::buffer(g(), Access::read),
                 Binding::buffer(of_x64 ? c_.x64 : c_.x, Access::read), Binding::buffer(c_.r, Access::write),
                 Binding::buffer(c_.partials, Access::write)},
                push0(static_cast<int>(lp::ResidualMode::with_norm), in_.has_rhs() ? 1 : 0),
                lp::quad_groups(k.decl, grid_), "laplace_residual");
    }

    void record_true_residual(bool of_x64)
    {
        residual(of_x64);
        scalars(lp::ScalarsMode::rr0);
        r_cur_ = &c_.r;
    }

    void refine(lp::VectorMode mode)
    {
        lp::run(rec_, lp::refine,
                {Binding::buffer(c_.e, Access::read), Binding::buffer(c_.x, Access::read_write),
                 Binding::buffer(c_.x64, Access::read_write)},
                push0(static_cast<int>(mode)), lp::quad_groups(lp::refine.decl, grid_), "laplace_refine");
    }

    void update(lp::VectorMode mode, const Buffer& a, const Buffer& b, const Buffer& e)
    {
        lp::run(rec_, lp::update,
                {Binding::buffer(c_.state, Access::read), Binding::buffer(a, Access::read),
                 Binding::buffer(b, Access::read), Binding::buffer(e, Access::read_write)},
                push0(static_cast<int>(mode)), lp::quad_groups(lp::update.decl, grid_), "pcg_update");
    }

    // z = M r_cur (with `fold`: r_cur -= alpha q first, into the other r buffer); `indirect`: skipped
    // once converged (an iteration's work).
    void vcycle(bool fold, bool indirect);

    // p = z (+ beta p, and e += alpha p: the previous step), q = A p, into the other p buffer.
    void cg_step(bool first);

    // Starts an inner solve A e = r (r holds the true residual) from e = 0; always runs.
    void record_pcg_start(double tolerance, double floor, int max_iterations);

    // Iterations, each skipped on the device once the iteration has converged.
    void record_pcg_iterations(int count, int max_iterations);

    // After a chunk in which the iteration stopped: the device ran `counters` of the recorded
    // iterations but the last one's step (it stops in the middle of iteration k, before its
    // conjugate-gradient step). Finds the direction buffer that step left and takes the skipped work
    // out of the traffic counters.
    void sync_stopped_chunk();

    // The last step e += alpha p: the next iteration would have added it (r is recomputed after it).
    void record_pcg_finish() { update(lp::VectorMode::cg_finish, *p_cur_, c_.dummy, c_.e); }

    double relative() const;

    void download_state() { rec_.download(c_.state, std::as_writable_bytes(std::span<lp::State>(&state_, 1))); }
    double read_residual(LaplaceReport& report, int iterations);

    bool running() const;

    void run_multigrid(LaplaceReport& report);

public:
    // One-submit solves (run_deferred): fp32 multigrid only.
    bool can_defer() const;
    void run_deferred(LaplaceReport* out);

private:
    void run_jacobi(LaplaceReport& report);
    gpu::Recorder& rec_;
    gpu::Context& context_;
    Level0Source in_;
    const LaplaceParams& params_;
    Box box_;
    const gpu::GpuImage* device_initial_;
    std::vector<gpu::PassTime>* times_;
    LaplaceGpuCache::Impl& c_;
    int channels_;
    lp::Grid grid_;
    bool mixed_ = false;
    bool hit_ = false;
    bool setup_recorded_ = false;
    const Buffer* r_cur_ = nullptr;  // the conjugate gradients' residual and direction (ping-pong)
    const Buffer* p_cur_ = nullptr;
    int recorded_ = 0;                        // iterations recorded in the current inner solve
    gpu::TrafficSnapshot iteration_traffic_;  // what one recorded iteration adds to the counters
    lp::State state_{};
};

}  // namespace celkit::ops
