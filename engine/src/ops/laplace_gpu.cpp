// GPU Laplace solver (ops/laplace.hpp): conjugate gradients preconditioned by one multigrid V-cycle
// per iteration (aggregation coarsening with the exact Galerkin operator, red-black Gauss-Seidel or
// damped Jacobi smoothing, a dense Cholesky solve on the coarsest level <= 64 cells), wrapped in
// iterative refinement: each outer step computes the true residual (in fp64 where the device has
// shaderFloat64) and solves for a correction in fp32; below params.fp32_floor the solution itself is
// accumulated in fp64 (mixed precision). Damped Jacobi is the baseline method.
//
// Piecewise-constant prolongation makes the Galerkin operator P^T A P about twice as stiff as the
// coarse discretisation of the same problem (in 2D a coarse edge sums two fine edges of the same
// weight, in 1D the edge count halves while the spacing doubles), so the plain V-cycle under-corrects
// and its cycle count grows with the grid. Scaling each coarse operator down (a coarse-correction
// factor, Braess 1995) restores it. Measured on lavapipe, 2 + 2 sweeps, cycles to 1e-5 at scale 0.5 /
// 0.55 / 0.6: the cartoon domain of `bench laplace` at 720x576 9 / 8 / 9 and at 2048x2048 - / 12 / 13;
// a Dirichlet-bordered square 720x576 - / 8 / 9, 2048x2048 - / 10 / 11. Unscaled, the square needs 50
// cycles at 720x576; a W-cycle with the unscaled operator reaches 13 there at 2.5x the time.
//
// The conjugate-gradient scalars live in a GPU state buffer (laplace_scalars.comp) so iterations never
// wait on the host; the host reads that buffer (144 bytes) after each chunk of iterations to decide
// whether to record more. Kernels: shaders/laplace_*.comp, declared in gpu/kernels.hpp.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/kernels.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/laplace.hpp"

namespace celkit::ops {

namespace {

namespace k = gpu::kernels;
using gpu::Access;
using gpu::Binding;
using gpu::Buffer;

constexpr VkBufferUsageFlags kUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
constexpr int kMaxOuter = 8;           // refinement steps; each usually gains several decades
constexpr double kInnerFloor = 1e-5;   // mixed precision: an inner fp32 solve reduces its residual by this
constexpr float kCoarseScale = 0.55f;  // coarse operators = 0.55 P^T A P, see below
constexpr double kInnerMargin = 0.9;   // inner target below the requested tolerance: the true residual
                                       // is a little above the recursively updated one

Buffer make_buffer(gpu::Context& context, VkDeviceSize bytes)
{
    return Buffer(context, std::max<VkDeviceSize>(bytes, 16), kUsage, gpu::MemoryUsage::device_local);
}

struct Level {
    int width = 0, height = 0;
    Buffer coef, member, parent;              // coefficient planes; member, parent: laplace_aggregate/attach.comp
    Buffer own_b, own_x, own_x_alt, own_res;  // coarse levels; level 0 uses the solver's r, z, z_alt, q
    const Buffer* b = nullptr;
    const Buffer* x = nullptr;
    const Buffer* x_alt = nullptr;
    const Buffer* res = nullptr;  // the residual restricted to the next level
    int quads_per_row() const { return (width + 3) / 4; }
    VkDeviceSize plane_quads() const { return VkDeviceSize{static_cast<std::uint32_t>(quads_per_row() * height)}; }
};

// The level-0 box inside the problem's images: the whole problem unless the solve is device-resident.
struct Box {
    int x0 = 0, y0 = 0, width = 0, height = 0;
};

class GpuSolver {
public:
    // Host mode (`external` null): the problem is the box, the solution is read back. Device mode: the
    // problem and `io` are full-frame, the level is `box`, the solution is written into io.solution in a
    // recording left in *external (which also holds the caller's earlier work for the first submit).
    GpuSolver(gpu::Context& context, const LaplaceProblem& problem, const LaplaceParams& params,
              std::vector<gpu::PassTime>* times, Box box = {}, const LaplaceDeviceIo* io = nullptr,
              std::unique_ptr<gpu::Recorder>* external = nullptr)
        : context_(context),
          problem_(problem),
          params_(params),
          times_(times),
          box_(external ? box : Box{0, 0, problem.width(), problem.height()}),
          io_(io),
          external_(external),
          width_(box_.width),
          height_(box_.height),
          channels_(problem.channels())
    {
        const auto& caps = context.caps();
        if (!caps.subgroup_arithmetic)
            throw Error("laplace: the GPU solver needs subgroup arithmetic in compute shaders (" + caps.name +
                        " has none)");
        mixed_ = params.method == LaplaceMethod::multigrid && params.tolerance < params.fp32_floor;
        if (mixed_ && !caps.shader_float64)
            throw InvalidArgument("laplace: tolerance " + std::to_string(params.tolerance) +
                                  " is below the fp32 floor (" + std::to_string(params.fp32_floor) + ") and " +
                                  caps.name + " has no shaderFloat64 for the mixed-precision path; ask for >= " +
                                  std::to_string(params.fp32_floor) + " or use the CPU backend");
        check_fits();
        allocate();
    }

    LaplaceResult run()
    {
        LaplaceResult result;
        result.report.method = params_.method;
        result.report.mixed_precision = mixed_;
        result.report.levels = static_cast<int>(levels_.size());
        if (params_.method == LaplaceMethod::jacobi)
            run_jacobi(result);
        else
            run_multigrid(result);
        if (!external_) result.solution = unpad();
        return result;
    }

    // Device mode without free pixels: the Dirichlet values into io.solution (recorded, not submitted).
    void write_dirichlet()
    {
        auto rec = first_recorder();
        record_level0(*rec);
        for (Buffer* b : {&levels_[0].coef, &c_, &dummy_}) (void)rec->transient<Buffer>(std::move(*b));
        rec_unpad(*rec);
        *external_ = std::move(rec);
    }

private:
    // Bytes of one channel-set of level-0 vectors (padded rows, 16 bytes per quad).
    VkDeviceSize plane_bytes() const
    {
        return VkDeviceSize{static_cast<std::uint32_t>(((width_ + 3) / 4) * height_)} * 16 *
               static_cast<VkDeviceSize>(channels_);
    }

    void check_fits() const
    {
        const VkDeviceSize range = context_.caps().max_storage_buffer_range;
        const VkDeviceSize coef = plane_bytes() / static_cast<VkDeviceSize>(channels_) * 5;
        const VkDeviceSize largest = std::max(coef, mixed_ ? plane_bytes() * 2 : plane_bytes());
        if (largest > range)
            throw InvalidArgument("laplace: a " + std::to_string(width_) + "x" + std::to_string(height_) + "x" +
                                  std::to_string(channels_) + " solve needs " + std::to_string(largest >> 20) +
                                  " MiB buffers, over the device's maxStorageBufferRange of " +
                                  std::to_string(range >> 20) + " MiB (use the CPU backend)");
    }

    void allocate()
    {
        const VkDeviceSize plane = plane_bytes();
        c_ = make_buffer(context_, plane);
        x_ = make_buffer(context_, plane);
        e_ = make_buffer(context_, plane);
        r_ = make_buffer(context_, plane);
        z_ = make_buffer(context_, plane);
        p_ = make_buffer(context_, plane);
        q_ = make_buffer(context_, plane);
        if (params_.smoother == Smoother::jacobi || params_.method == LaplaceMethod::jacobi)
            z_alt_ = make_buffer(context_, plane);
        if (mixed_) x64_ = make_buffer(context_, plane * 2);
        state_ = make_buffer(context_, sizeof(k::LaplaceState));
        dummy_ = make_buffer(context_, 16);

        int w = width_, h = height_;
        const bool multigrid = params_.method == LaplaceMethod::multigrid;
        for (;;) {
            Level& level = levels_.emplace_back();
            level.width = w;
            level.height = h;
            const VkDeviceSize quads = level.plane_quads();
            level.coef = make_buffer(context_, quads * 16 * 5);
            level.member = make_buffer(context_, quads * 16);
            level.parent = make_buffer(context_, quads * 16);
            if (levels_.size() > 1) {
                const VkDeviceSize planes = quads * 16 * static_cast<VkDeviceSize>(channels_);
                level.own_b = make_buffer(context_, planes);
                level.own_x = make_buffer(context_, planes);
                level.own_res = make_buffer(context_, planes);
                if (params_.smoother == Smoother::jacobi) level.own_x_alt = make_buffer(context_, planes);
            }
            if (!multigrid || w * h <= k::kLaplaceCoarseCells) break;
            w = (w + 1) / 2;
            h = (h + 1) / 2;
        }
        levels_[0].b = &r_;
        levels_[0].x = &z_;
        levels_[0].x_alt = &z_alt_;
        levels_[0].res = &q_;                               // q is free during the V-cycle
        for (std::size_t l = 1; l < levels_.size(); ++l) {  // the vector no longer moves
            levels_[l].b = &levels_[l].own_b;
            levels_[l].x = &levels_[l].own_x;
            levels_[l].x_alt = &levels_[l].own_x_alt;
            levels_[l].res = &levels_[l].own_res;
        }
        const std::array<std::uint32_t, 3> g = quad_groups(levels_[0]);
        groups0_ = g[0] * g[1];
        partials_ = make_buffer(context_, VkDeviceSize{groups0_} * 2 * 4 * sizeof(float));
    }

    // Quad kernels: kLaplaceBlock quads of a row per invocation.
    static std::array<std::uint32_t, 3> quad_groups(const Level& level)
    {
        return gpu::groups_for(k::laplace_apply, static_cast<std::uint32_t>(level.quads_per_row()),
                               static_cast<std::uint32_t>(level.height), 1, {k::kLaplaceBlock, 1, 1});
    }
    // Setup-time kernels: one cell per invocation (padded rows when `padded`).
    static std::array<std::uint32_t, 3> cell_groups(const Level& level, bool padded)
    {
        const int w = padded ? 4 * level.quads_per_row() : level.width;
        return gpu::groups_for(k::laplace_setup, static_cast<std::uint32_t>(w),
                               static_cast<std::uint32_t>(level.height));
    }

    k::LaplacePush push(const Level& level, int mode = 0, const Level* coarse = nullptr) const
    {
        return {level.width,
                level.height,
                channels_,
                mode,
                coarse ? coarse->width : 0,
                coarse ? coarse->height : 0,
                params_.jacobi_omega,
                0};
    }

    std::unique_ptr<gpu::Recorder> recorder() const
    {
        return std::make_unique<gpu::Recorder>(context_, times_ ? 4096u : 0u);
    }
    // The first recording: the caller's in device mode (its earlier work rides along).
    std::unique_ptr<gpu::Recorder> first_recorder() const { return external_ ? std::move(*external_) : recorder(); }

    k::LaplaceWindowPush window_push(int mode) const
    {
        return {width_, height_, channels_, mode, box_.x0, box_.y0, problem_.width(), problem_.height()};
    }

    // The end of a solve: host mode reads the solution back in `rec`; device mode leaves a fresh
    // recording with the solution's copy into io.solution for the caller.
    void finish_solution(gpu::Recorder& rec)
    {
        if (!external_) {
            download_solution(rec);
            return;
        }
        *external_ = recorder();
        rec_unpad(**external_);
    }

    // The copy into io.solution. The recording outlives the solver: it takes over the buffers it reads.
    void rec_unpad(gpu::Recorder& rec)
    {
        const Buffer& kind = rec.transient<Buffer>(std::move(kind_));
        const Buffer& x = rec.transient<Buffer>(std::move(x_));
        rec.dispatch(k::laplace_unpad,
                     {Binding::buffer(kind, Access::read), Binding::buffer(x, Access::read),
                      Binding::buffer(io_->solution->buffer(), Access::read_write)},
                     window_push(0),
                     gpu::groups_for(k::laplace_unpad, static_cast<std::uint32_t>(width_),
                                     static_cast<std::uint32_t>(height_)),
                     "laplace_unpad");
    }

    void submit(gpu::Recorder& rec)
    {
        auto t = rec.submit();
        if (times_) times_->insert(times_->end(), t.begin(), t.end());
    }

    // The level-0 solution without the row padding.
    ImageF unpad() const
    {
        ImageF out(width_, height_, channels_);
        const std::size_t pitch = 4 * static_cast<std::size_t>((width_ + 3) / 4);
        const std::size_t w = static_cast<std::size_t>(width_), h = static_cast<std::size_t>(height_);
        for (int c = 0; c < channels_; ++c)
            for (std::size_t y = 0; y < h; ++y)
                std::copy_n(padded_.data() + (static_cast<std::size_t>(c) * h + y) * pitch, w,
                            out.plane(c).data() + y * w);
        return out;
    }

    void download_solution(gpu::Recorder& rec)
    {
        padded_.resize(plane_bytes() / sizeof(float));
        rec.download(x_, std::as_writable_bytes(std::span<float>(padded_)));
    }

    // ---- recording ----

    // Level 0 from the problem's images (full-frame in device mode), read through the box.
    void record_level0(gpu::Recorder& rec)
    {
        const std::size_t count = problem_.kind.plane_size();
        kind_ = make_buffer(context_, (count + 3) / 4 * 4);  // kept: laplace_unpad reads it
        rec.upload(kind_, std::as_bytes(problem_.kind.data()));
        const Buffer* weights = io_ && io_->weights ? &io_->weights->buffer() : nullptr;
        if (!weights) {
            weights = &rec.transient<Buffer>(make_buffer(context_, count * 2 * sizeof(float)));
            if (problem_.weights.empty()) {
                const std::vector<float> ones(count * 2, 1.0f);
                rec.upload(*weights, std::as_bytes(std::span<const float>(ones)));
            } else {
                rec.upload(*weights, std::as_bytes(problem_.weights.data()));
            }
        }
        const VkDeviceSize input_bytes = count * static_cast<std::size_t>(channels_) * sizeof(float);
        const Buffer& values = rec.transient<Buffer>(make_buffer(context_, input_bytes));
        rec.upload(values, std::as_bytes(problem_.values.data()));
        int flags = 0;
        const Buffer* rhs = &dummy_;
        if (!problem_.rhs.empty()) {
            rhs = &rec.transient<Buffer>(make_buffer(context_, input_bytes));
            rec.upload(*rhs, std::as_bytes(problem_.rhs.data()));
            flags |= 1;
        }
        const Buffer* initial = &dummy_;
        if (io_ && io_->initial) {
            initial = &io_->initial->buffer();
            flags |= 2;
        } else if (params_.initial) {
            initial = &rec.transient<Buffer>(make_buffer(context_, input_bytes));
            rec.upload(*initial, std::as_bytes(params_.initial->data()));
            flags |= 2;
        }
        Level& l0 = levels_[0];
        rec.dispatch(k::laplace_setup,
                     {Binding::buffer(kind_, Access::read), Binding::buffer(*weights, Access::read),
                      Binding::buffer(values, Access::read), Binding::buffer(*rhs, Access::read),
                      Binding::buffer(*initial, Access::read), Binding::buffer(l0.coef, Access::write),
                      Binding::buffer(c_, Access::write), Binding::buffer(x_, Access::write)},
                     window_push(flags), cell_groups(l0, true), "laplace_setup");
    }

    void record_setup(gpu::Recorder& rec)
    {
        record_level0(rec);
        for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
            const Level& fine = levels_[l];
            const Level& coarse = levels_[l + 1];
            k::LaplacePush p = push(fine, 0, &coarse);
            rec.dispatch(k::laplace_aggregate,
                         {Binding::buffer(fine.coef, Access::read), Binding::buffer(fine.member, Access::write)}, p,
                         cell_groups(coarse, false), "laplace_aggregate");
            rec.dispatch(k::laplace_attach,
                         {Binding::buffer(fine.coef, Access::read), Binding::buffer(fine.member, Access::read),
                          Binding::buffer(fine.parent, Access::write)},
                         p, cell_groups(fine, true), "laplace_attach");
            p.omega = kCoarseScale;
            rec.dispatch(k::laplace_coarsen,
                         {Binding::buffer(fine.coef, Access::read), Binding::buffer(fine.parent, Access::read),
                          Binding::buffer(coarse.coef, Access::write)},
                         p, cell_groups(coarse, true), "laplace_coarsen");
        }
        // ||c||^2: the denominator of the relative residual.
        dot(rec, c_, c_);
        scalars(rec, 0);
        if (mixed_) refine(rec, 0);
    }

    void scalars(gpu::Recorder& rec, int mode, double tol = 0.0, double floor = 0.0, int max_iterations = 0)
    {
        const k::LaplaceScalarsPush p{mode,
                                      static_cast<std::int32_t>(groups0_),
                                      channels_,
                                      max_iterations,
                                      static_cast<float>(tol * tol),
                                      static_cast<float>(floor * floor),
                                      0,
                                      0};
        rec.dispatch(k::laplace_scalars,
                     {Binding::buffer(partials_, Access::read), Binding::buffer(state_, Access::read_write)}, p,
                     {1, 1, 1}, "laplace_scalars");
    }

    void refine(gpu::Recorder& rec, int mode)
    {
        rec.dispatch(k::laplace_refine,
                     {Binding::buffer(e_, Access::read), Binding::buffer(x_, Access::read_write),
                      Binding::buffer(x64_, Access::read_write)},
                     push(levels_[0], mode), quad_groups(levels_[0]), "laplace_refine");
    }

    // res = b - A x on a level (mode 0), or on level 0 with ||r||^2 into the state (mode 1).
    void residual(gpu::Recorder& rec, const gpu::KernelDecl& decl, const Level& level, const Buffer& b, const Buffer& x,
                  const Buffer& res, int mode, const char* name)
    {
        rec.dispatch(decl,
                     {Binding::buffer(level.coef, Access::read), Binding::buffer(b, Access::read),
                      Binding::buffer(x, Access::read), Binding::buffer(res, Access::write),
                      Binding::buffer(mode == 1 ? partials_ : dummy_, Access::write)},
                     push(level, mode), quad_groups(level), name);
    }

    // r = c - A x with ||r||^2 into state.rr0: the true residual of the current solution (fp64 arithmetic
    // where available; fp64 x in mixed precision).
    void record_residual(gpu::Recorder& rec, bool of_x64)
    {
        const bool f64 = context_.caps().shader_float64;
        const gpu::KernelDecl& decl = of_x64 ? k::laplace_residual_x64
                                      : f64  ? k::laplace_residual_f64
                                             : k::laplace_residual;
        residual(rec, decl, levels_[0], c_, of_x64 ? x64_ : x_, r_, 1, "laplace_residual");
        scalars(rec, 1);
    }

    // z = M r: one V-cycle from z = 0. Returns the level-0 buffer holding z.
    const Buffer& vcycle(gpu::Recorder& rec)
    {
        const std::size_t last = levels_.size() - 1;
        std::vector<const Buffer*> current(levels_.size());
        for (std::size_t l = 0; l < last; ++l) {
            const Level& fine = levels_[l];
            const Level& coarse = levels_[l + 1];
            current[l] = pre_smooth(rec, fine);
            residual(rec, k::laplace_residual, fine, *fine.b, *current[l], *fine.res, 0,
                     l == 0 ? "mg_residual_l0" : "mg_residual");
            rec.dispatch(k::laplace_restrict,
                         {Binding::buffer(*fine.res, Access::read), Binding::buffer(fine.parent, Access::read),
                          Binding::buffer(*coarse.b, Access::write)},
                         push(fine, 0, &coarse), cell_groups(coarse, true), "mg_restrict");
        }
        const Level& coarsest = levels_[last];
        rec.dispatch(k::laplace_coarse_solve,
                     {Binding::buffer(coarsest.coef, Access::read), Binding::buffer(*coarsest.b, Access::read),
                      Binding::buffer(*coarsest.x, Access::write)},
                     push(coarsest), {1, 1, 1}, "mg_coarse_solve");
        current[last] = coarsest.x;
        for (std::size_t l = last; l-- > 0;) {
            rec.dispatch(
                k::laplace_prolong,
                {Binding::buffer(levels_[l].parent, Access::read), Binding::buffer(*current[l + 1], Access::read),
                 Binding::buffer(*current[l], Access::read_write)},
                push(levels_[l], 0, &levels_[l + 1]), quad_groups(levels_[l]), "mg_prolong");
            current[l] = post_smooth(rec, levels_[l], *current[l]);
        }
        return *current[0];
    }

    // Level 0 separately: its passes are the ones to compare with the device's bandwidth.
    const char* smooth_name(const Level& level) const { return &level == &levels_[0] ? "mg_smooth_l0" : "mg_smooth"; }

    void rb_sweep(gpu::Recorder& rec, const Level& level, int mode, int parity)
    {
        k::LaplacePush p = push(level, mode);
        p.parity = parity;
        rec.dispatch(k::laplace_rbgs,
                     {Binding::buffer(level.coef, Access::read), Binding::buffer(*level.b, Access::read),
                      Binding::buffer(*level.x, Access::read_write)},
                     p, quad_groups(level), smooth_name(level));
    }

    // Jacobi sweep from `in` to the other buffer of the level; returns the buffer written.
    const Buffer& jacobi_sweep(gpu::Recorder& rec, const Level& level, int mode, const Buffer& in, const Buffer& b,
                               const char* name)
    {
        const Buffer& out = &in == level.x ? *level.x_alt : *level.x;
        rec.dispatch(k::laplace_jacobi,
                     {Binding::buffer(level.coef, Access::read), Binding::buffer(b, Access::read),
                      Binding::buffer(in, Access::read), Binding::buffer(out, Access::write)},
                     push(level, mode), quad_groups(level), name);
        return out;
    }

    const Buffer* pre_smooth(gpu::Recorder& rec, const Level& level)
    {
        const int sweeps = std::max(1, params_.pre_smooth);
        if (params_.smoother == Smoother::red_black_gauss_seidel) {
            rb_sweep(rec, level, 0, 0);  // red from x = 0
            rb_sweep(rec, level, 1, 1);
            for (int s = 1; s < sweeps; ++s) {
                rb_sweep(rec, level, 1, 0);
                rb_sweep(rec, level, 1, 1);
            }
            return level.x;
        }
        // Jacobi from zero writes level.x (as if x_alt held the zero guess).
        const Buffer* cur = &jacobi_sweep(rec, level, 0, *level.x_alt, *level.b, smooth_name(level));
        for (int s = 1; s < sweeps; ++s) cur = &jacobi_sweep(rec, level, 1, *cur, *level.b, smooth_name(level));
        return cur;
    }

    // After the prolongation into `cur`: black then red (the adjoint of the pre-smoother), or Jacobi.
    const Buffer* post_smooth(gpu::Recorder& rec, const Level& level, const Buffer& cur)
    {
        const int sweeps = std::max(1, params_.post_smooth);
        if (params_.smoother == Smoother::red_black_gauss_seidel) {
            for (int s = 0; s < sweeps; ++s) {
                rb_sweep(rec, level, 1, 1);
                rb_sweep(rec, level, 1, 0);
            }
            return level.x;
        }
        const Buffer* out = &cur;
        for (int s = 0; s < sweeps; ++s) out = &jacobi_sweep(rec, level, 1, *out, *level.b, smooth_name(level));
        return out;
    }

    void dot(gpu::Recorder& rec, const Buffer& a, const Buffer& b)
    {
        const Level& l0 = levels_[0];
        rec.dispatch(k::laplace_dot,
                     {Binding::buffer(l0.coef, Access::read), Binding::buffer(a, Access::read),
                      Binding::buffer(b, Access::read), Binding::buffer(partials_, Access::write)},
                     push(l0), quad_groups(l0), "laplace_dot");
    }

    void update(gpu::Recorder& rec, int mode, const Buffer& a, const Buffer& b, const Buffer& e, const Buffer& r)
    {
        rec.dispatch(
            k::laplace_update,
            {Binding::buffer(state_, Access::read), Binding::buffer(a, Access::read), Binding::buffer(b, Access::read),
             Binding::buffer(e, Access::read_write), Binding::buffer(r, Access::read_write)},
            push(levels_[0], mode), quad_groups(levels_[0]), "pcg_update");
    }

    // Starts an inner solve A e = r (r holds the true residual) from e = 0.
    void record_pcg_start(gpu::Recorder& rec, double tolerance, double floor, int max_iterations)
    {
        rec.fill(e_, 0);
        const Buffer& z = vcycle(rec);
        dot(rec, r_, z);
        scalars(rec, 2, tolerance, floor, max_iterations);
        update(rec, 2, z, dummy_, p_, dummy_);
    }

    void record_pcg_iterations(gpu::Recorder& rec, int count, int max_iterations)
    {
        const Level& l0 = levels_[0];
        for (int i = 0; i < count; ++i) {
            rec.dispatch(k::laplace_apply,
                         {Binding::buffer(l0.coef, Access::read), Binding::buffer(p_, Access::read),
                          Binding::buffer(q_, Access::write), Binding::buffer(partials_, Access::write)},
                         push(l0), quad_groups(l0), "pcg_apply");
            scalars(rec, 3);
            update(rec, 0, p_, q_, e_, r_);
            const Buffer& z = vcycle(rec);
            dot(rec, r_, z);
            scalars(rec, 4, 0.0, 0.0, max_iterations);
            update(rec, 1, z, dummy_, p_, dummy_);
        }
    }

    double relative(const k::LaplaceState& s) const
    {
        double worst = 0.0;
        for (int c = 0; c < channels_; ++c) {
            const double base = state_host_.cnorm[c] > 0.0f ? state_host_.cnorm[c] : 1.0;
            worst = std::max(worst, std::sqrt(std::max(0.0, static_cast<double>(s.rr0[c])) / base));
        }
        return worst;
    }

    void download_state(gpu::Recorder& rec, const Buffer& state, k::LaplaceState& host)
    {
        rec.download(state, std::as_writable_bytes(std::span<k::LaplaceState>(&host, 1)));
    }

    void run_multigrid(LaplaceResult& result)
    {
        const int max_total = params_.max_iterations > 0 ? params_.max_iterations : 100;
        const int first_chunk = params_.check_every > 0 ? params_.check_every : 8;
        const int chunk = params_.check_every > 0 ? params_.check_every : 4;
        const double floor = mixed_ ? kInnerFloor : 0.0;
        const double inner_tol = kInnerMargin * params_.tolerance;
        int total = 0;
        double previous = INFINITY;
        auto rec = first_recorder();
        record_setup(*rec);
        record_residual(*rec, mixed_);
        for (int outer = 0;; ++outer) {
            const int budget = max_total - total;
            record_pcg_start(*rec, inner_tol, floor, budget);
            record_pcg_iterations(*rec, std::min(first_chunk, budget), budget);
            download_state(*rec, state_, state_host_);
            submit(*rec);
            int done = static_cast<int>(std::min(first_chunk, budget));
            while (std::any_of(state_host_.running, state_host_.running + 4, [](std::uint32_t v) { return v != 0; }) &&
                   done < budget) {
                rec = recorder();
                const int count = std::min(chunk, budget - done);
                record_pcg_iterations(*rec, count, budget);
                download_state(*rec, state_, state_host_);
                submit(*rec);
                done += count;
            }
            total += static_cast<int>(state_host_.counters[0]);

            // Apply the correction, then the true residual decides (the solution is read back with it).
            rec = recorder();
            if (mixed_) {
                refine(*rec, 1);
                record_residual(*rec, true);
                refine(*rec, 2);
            } else {
                rec->dispatch(k::laplace_add,
                              {Binding::buffer(e_, Access::read), Binding::buffer(x_, Access::read_write)},
                              push(levels_[0]), quad_groups(levels_[0]), "laplace_add");
                record_residual(*rec, false);
            }
            download_state(*rec, state_, state_host_);
            if (!external_) download_solution(*rec);
            submit(*rec);
            const double rel = relative(state_host_);
            result.report.relative_residual = rel;
            result.report.iterations = total;
            if (rel <= params_.tolerance || outer + 1 >= kMaxOuter || total >= max_total || !(rel < 0.5 * previous)) {
                if (external_) finish_solution(*rec);
                break;
            }
            previous = rel;
            rec = recorder();  // next refinement step from the residual just computed into r
        }
        result.report.converged = result.report.relative_residual <= params_.tolerance;
    }

    void run_jacobi(LaplaceResult& result)
    {
        const int max_total = params_.max_iterations > 0 ? params_.max_iterations : 20000;
        const int chunk = std::max(2, (params_.check_every > 0 ? params_.check_every : 100) / 2 * 2);  // even
        const Level& l0 = levels_[0];
        auto rec = first_recorder();
        record_setup(*rec);
        int total = 0;
        const Buffer* cur = &x_;
        for (;;) {
            const int count = std::min(chunk, max_total - total);
            for (int i = 0; i < count; ++i) {
                const Buffer& other = cur == &x_ ? z_alt_ : x_;
                rec->dispatch(k::laplace_jacobi,
                              {Binding::buffer(l0.coef, Access::read), Binding::buffer(c_, Access::read),
                               Binding::buffer(*cur, Access::read), Binding::buffer(other, Access::write)},
                              push(l0, 1), quad_groups(l0), "jacobi");
                cur = &other;
            }
            total += count;
            if (cur != &x_) {  // odd count (only at the cap): bring the iterate home
                rec->copy(*cur, 0, x_, 0, plane_bytes());
                cur = &x_;
            }
            record_residual(*rec, false);
            download_state(*rec, state_, state_host_);
            submit(*rec);
            const double rel = relative(state_host_);
            result.report.relative_residual = rel;
            result.report.iterations = total;
            if (rel <= params_.tolerance || total >= max_total || !std::isfinite(rel)) break;
            rec = recorder();
        }
        if (external_) {
            finish_solution(*rec);
        } else {
            rec = recorder();
            download_solution(*rec);
            submit(*rec);
        }
        result.report.converged = result.report.relative_residual <= params_.tolerance;
    }

    gpu::Context& context_;
    const LaplaceProblem& problem_;
    const LaplaceParams& params_;
    std::vector<gpu::PassTime>* times_;
    Box box_;
    const LaplaceDeviceIo* io_;
    std::unique_ptr<gpu::Recorder>* external_;
    int width_, height_, channels_;
    bool mixed_ = false;
    std::vector<Level> levels_;
    Buffer c_, x_, e_, r_, z_, z_alt_, p_, q_, x64_, state_, dummy_, partials_, kind_;
    std::vector<float> padded_;  // the level-0 solution as read back
    std::uint32_t groups0_ = 0;
    k::LaplaceState state_host_{};
};

// What both GPU entries refuse before any work.
void check_gpu_solve(const LaplaceProblem& problem, const LaplaceParams& params)
{
    validate(problem);
    if (params.method != LaplaceMethod::multigrid && params.method != LaplaceMethod::jacobi)
        throw InvalidArgument(std::string("laplace: method ") + laplace_method_name(params.method) +
                              " runs on the CPU backend (GPU: multigrid or jacobi)");
    if (!(params.tolerance > 0.0)) throw InvalidArgument("laplace: tolerance must be positive");
}

}  // namespace

LaplaceReport solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params,
                                std::unique_ptr<gpu::Recorder>& rec, const LaplaceDeviceIo& io,
                                std::vector<gpu::PassTime>* pass_times)
{
    check_gpu_solve(problem, params);
    if (!rec) throw InvalidArgument("laplace: the device-resident solve needs a recording to continue");
    const int w = problem.width(), h = problem.height(), channels = problem.channels();
    auto fits = [&](const gpu::GpuImage* g, int min_channels, int max_channels, const char* what) {
        if (g && (g->width() != w || g->height() != h || g->channels() < min_channels || g->channels() > max_channels))
            throw InvalidArgument(std::string("laplace: the device ") + what + " image must be " + std::to_string(w) + "x" +
                                  std::to_string(h) + " with " + std::to_string(min_channels) +
                                  (min_channels == max_channels ? "" : "+") + " channels");
    };
    if (!io.solution) throw InvalidArgument("laplace: the device-resident solve needs a solution image");
    fits(io.weights, 2, 2, "weights");
    fits(io.initial, channels, channels, "initial");
    fits(io.solution, channels, 4, "solution");
    const ImageF* host_initial = io.initial ? nullptr : params.initial;
    if (host_initial && (host_initial->width() != w || host_initial->height() != h || host_initial->channels() != channels))
        throw InvalidArgument("laplace: initial guess must match the problem's size and channels");
    LaplaceParams p = params;
    p.initial = host_initial;
    const GaugedProblem gauged = apply_gauge(problem, host_initial);
    LaplaceReport report;
    report.method = params.method;
    report.free_pixels = gauged.free_pixels;
    report.gauge_components = gauged.gauge_components;
    // The level is the bounding box of the non-outside pixels (the character, not the frame).
    Box box{w, h, 0, 0};
    int x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (problem.kind.at(x, y) != static_cast<std::uint8_t>(PixelKind::outside))
                box.x0 = std::min(box.x0, x), x1 = std::max(x1, x), box.y0 = std::min(box.y0, y), y1 = std::max(y1, y);
    if (x1 < 0) {  // nothing to write
        report.converged = true;
        return report;
    }
    box.width = x1 - box.x0 + 1;
    box.height = y1 - box.y0 + 1;
    GpuSolver solver(rec->context(), gauged.problem, p, pass_times, box, &io, &rec);
    if (gauged.free_pixels == 0) {
        solver.write_dirichlet();
        report.converged = true;
        return report;
    }
    LaplaceReport solved = solver.run().report;
    solved.free_pixels = gauged.free_pixels;
    solved.gauge_components = gauged.gauge_components;
    return solved;
}

LaplaceResult solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params, gpu::Context& context,
                                std::vector<gpu::PassTime>* pass_times)
{
    check_gpu_solve(problem, params);
    if (params.initial && (params.initial->width() != problem.width() || params.initial->height() != problem.height() ||
                           params.initial->channels() != problem.channels()))
        throw InvalidArgument("laplace: initial guess must match the problem's size and channels");
    GaugedProblem gauged = apply_gauge(problem, params.initial);
    if (gauged.free_pixels == 0) {  // nothing to solve: Dirichlet values, 0 outside
        LaplaceResult result;
        result.solution = ImageF(problem.width(), problem.height(), problem.channels());
        for (int c = 0; c < problem.channels(); ++c)
            for (std::size_t i = 0; i < problem.kind.plane_size(); ++i)
                result.solution.plane(c)[i] = problem.kind.data()[i] == static_cast<std::uint8_t>(PixelKind::outside)
                                                  ? 0.0f
                                                  : gauged.problem.values.plane(c)[i];
        result.report.method = params.method;
        result.report.converged = true;
        result.report.gauge_components = gauged.gauge_components;
        return result;
    }
    GpuSolver solver(context, gauged.problem, params, pass_times);
    LaplaceResult result = solver.run();
    result.report.free_pixels = gauged.free_pixels;
    result.report.gauge_components = gauged.gauge_components;
    return result;
}

}  // namespace celkit::ops
