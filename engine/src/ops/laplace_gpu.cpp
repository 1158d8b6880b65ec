// GPU Laplace solver (ops/laplace.hpp): conjugate gradients preconditioned by one black-box multigrid
// V-cycle per iteration (laplace_multigrid.hpp), wrapped in iterative refinement: each outer step
// computes the true residual (in fp64 where the device has shaderFloat64) and solves for a correction
// in fp32; below params.fp32_floor the solution itself is accumulated in fp64 (mixed precision).
// Damped Jacobi is the baseline method.
//
// The conjugate-gradient scalars live in a GPU state buffer (laplace_scalars.comp), so iterations never
// wait on the host; the solver reads that buffer (144 bytes) after each chunk of iterations, through
// Recorder::flush(), to decide whether to record more. The hierarchy and the level-0 vectors are kept
// in a LaplaceGpuCache between solves of the same operator.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/laplace.hpp"
#include "laplace_kernels.hpp"
#include "laplace_multigrid.hpp"

namespace celkit::ops {

namespace lp = laplace;
using gpu::Access;
using gpu::Binding;
using gpu::Buffer;

namespace {

constexpr int kMaxOuter = 8;          // refinement steps; each usually gains several decades
constexpr double kInnerFloor = 1e-5;  // mixed precision: an inner fp32 solve reduces its residual by this
constexpr double kInnerMargin = 0.9;  // inner target below the requested tolerance: the true residual
                                      // is a little above the recursively updated one

// The level-0 box inside the problem's images.
struct Box {
    int x0 = 0, y0 = 0, width = 0, height = 0;
};

// 64-bit hash of the bytes of an operator (kinds and weights), to find a cached hierarchy.
std::uint64_t hash_bytes(std::uint64_t h, std::span<const std::byte> bytes)
{
    std::size_t i = 0;
    for (; i + 8 <= bytes.size(); i += 8) {
        std::uint64_t v;
        std::memcpy(&v, bytes.data() + i, 8);
        h = (h ^ v) * 0x100000001b3ull;
        h ^= h >> 29;
    }
    for (; i < bytes.size(); ++i) h = (h ^ std::to_integer<std::uint64_t>(bytes[i])) * 0x100000001b3ull;
    return h;
}

}  // namespace

// Level 0 of the cached operator: its packed words, vectors and scalars, and the hierarchy above it.
struct LaplaceGpuCache::Impl {
    std::uint64_t key = 0;
    bool valid = false;  // coef and the hierarchy hold the operator `key`
    int setups = 0;
    lp::Grid grid;
    int channels = 0;
    bool mixed = false;
    LaplaceMethod method = LaplaceMethod::multigrid;
    std::unique_ptr<lp::Multigrid> mg;
    Buffer coef, x, g, r, r2, z_pre, z, p, p2, q, e, x64, state, partials, dummy;
    Buffer args;     // the iterations' indirect dispatch commands: live ones, then their templates
    int shapes = 0;  // commands in each half
    int last_iterations = 5;  // of the last solve (sizes the first chunk of the next)
    std::uint32_t groups0 = 0;      // workgroups of the level-0 quad kernels (the true residual)
    std::uint32_t pipe_groups = 0;  // workgroups of the pipe kernels (the conjugate gradients)
};

LaplaceGpuCache::LaplaceGpuCache() : impl_(std::make_unique<Impl>()) {}
LaplaceGpuCache::~LaplaceGpuCache() = default;
LaplaceGpuCache::LaplaceGpuCache(LaplaceGpuCache&&) noexcept = default;
LaplaceGpuCache& LaplaceGpuCache::operator=(LaplaceGpuCache&&) noexcept = default;
int LaplaceGpuCache::setups() const { return impl_->setups; }
LaplaceGpuCache::Impl& LaplaceGpuCache::impl() { return *impl_; }

namespace {

class GpuSolve {
public:
    // `problem` is gauged and full-frame; the level is `box`. Device inputs may replace the weights
    // (then `weights_key` names them) and the initial guess.
    GpuSolve(gpu::Recorder& rec, const LaplaceProblem& problem, const LaplaceParams& params, Box box,
             const gpu::GpuImage* weights, std::uint64_t weights_key, const gpu::GpuImage* initial,
             LaplaceGpuCache& cache, std::vector<gpu::PassTime>* times)
        : rec_(rec),
          context_(rec.context()),
          problem_(problem),
          params_(params),
          box_(box),
          device_weights_(weights),
          device_initial_(initial),
          times_(times),
          c_(cache.impl()),
          channels_(problem.channels())
    {
        const auto& caps = context_.caps();
        if (!caps.subgroup_arithmetic || !lp::pipe_supported(context_))
            throw Error("laplace: the GPU solver needs subgroup arithmetic and relative shuffles in compute shaders, "
                        "in subgroups of 4 to 64 lanes (" + caps.name + " has " +
                        (caps.subgroup_arithmetic ? "" : "no arithmetic, ") + std::to_string(caps.subgroup_size) + " lanes)");
        mixed_ = params.method == LaplaceMethod::multigrid && params.tolerance < params.fp32_floor;
        if (mixed_ && !caps.shader_float64)
            throw InvalidArgument("laplace: tolerance " + std::to_string(params.tolerance) +
                                  " is below the fp32 floor (" + std::to_string(params.fp32_floor) + ") and " +
                                  caps.name + " has no shaderFloat64 for the mixed-precision path; ask for >= " +
                                  std::to_string(params.fp32_floor) + " or use the CPU backend");
        grid_ = {box.width, box.height};
        check_fits();
        prepare(weights_key);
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
        const lp::WindowPush push{grid_.width, grid_.height, channels_, 0, box_.x0, box_.y0, problem_.width(), problem_.height()};
        lp::run(rec_, lp::unpad,
                {Binding::buffer(c_.coef, Access::read), Binding::buffer(c_.x, Access::read),
                 Binding::buffer(solution.buffer(), Access::read_write)},
                push, lp::cell_groups(lp::unpad.decl, grid_, false), "laplace_unpad");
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
                std::copy_n(padded.data() + (static_cast<std::size_t>(c) * h + y) * pitch, w, out.plane(c).data() + y * w);
        return out;
    }

private:
    VkDeviceSize vector_bytes() const { return grid_.plane_quads() * 16 * static_cast<VkDeviceSize>(channels_); }

    void check_fits() const
    {
        const VkDeviceSize range = context_.caps().max_storage_buffer_range;
        const VkDeviceSize largest = std::max(grid_.plane_quads() * 16 * 5, mixed_ ? vector_bytes() * 2 : vector_bytes());
        if (largest > range)
            throw InvalidArgument("laplace: a " + std::to_string(grid_.width) + "x" + std::to_string(grid_.height) + "x" +
                                  std::to_string(channels_) + " solve needs " + std::to_string(largest >> 20) +
                                  " MiB buffers, over the device's maxStorageBufferRange of " +
                                  std::to_string(range >> 20) + " MiB (use the CPU backend)");
    }

    // The cache's level 0 for this problem: the same operator reuses the packed words and the hierarchy.
    void prepare(std::uint64_t weights_key)
    {
        std::uint64_t key = 0xcbf29ce484222325ull;
        const std::int32_t shape[8] = {box_.x0, box_.y0, box_.width, box_.height, channels_, problem_.width(),
                                       static_cast<std::int32_t>(params_.method), 0};
        key = hash_bytes(key, std::as_bytes(std::span<const std::int32_t>(shape)));
        key = hash_bytes(key, std::as_bytes(problem_.kind.data()));
        if (device_weights_)
            key = weights_key ? hash_bytes(key, std::as_bytes(std::span<const std::uint64_t>(&weights_key, 1))) : 0;
        else
            key = hash_bytes(key, std::as_bytes(problem_.weights.data()));
        const bool layout_ok = c_.grid.width == grid_.width && c_.grid.height == grid_.height && c_.channels == channels_ &&
                               c_.method == params_.method && (!mixed_ || c_.mixed);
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
            c_.coef = lp::make_buffer(context_, grid_.plane_cells() * 4);
            for (Buffer* b : {&c_.x, &c_.r, &c_.z, &c_.q, &c_.e}) *b = lp::make_buffer(context_, v);
            if (params_.method == LaplaceMethod::multigrid)
                for (Buffer* b : {&c_.r2, &c_.z_pre, &c_.p, &c_.p2}) *b = lp::make_buffer(context_, v);
            if (mixed_) c_.x64 = lp::make_buffer(context_, v * 2);
            c_.state = lp::make_buffer(context_, sizeof(lp::State));
            c_.dummy = lp::make_buffer(context_, 16);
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
                    for (const auto& g : shapes) words.insert(words.end(), g.begin(), g.end());
                c_.args = Buffer(context_, words.size() * sizeof(std::uint32_t),
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 gpu::MemoryUsage::device_local);
                rec_.upload(c_.args, std::as_bytes(std::span<const std::uint32_t>(words)));
            }
            c_.partials = lp::make_buffer(context_, VkDeviceSize{std::max(c_.groups0, c_.pipe_groups)} * 2 * 16);
        }
        if (!problem_.rhs.empty() && c_.g.size() < vector_bytes()) c_.g = lp::make_buffer(context_, vector_bytes());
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
        const std::size_t count = problem_.kind.plane_size();
        const lp::WindowPush base{grid_.width, grid_.height, channels_, 0, box_.x0, box_.y0, problem_.width(), problem_.height()};
        const Buffer* kind = &c_.dummy;
        const Buffer* weights = &c_.dummy;
        int flags = 0;
        if (!hit_) {
            kind = &rec_.transient<Buffer>(lp::make_buffer(context_, (count + 3) / 4 * 4));
            rec_.upload(*kind, std::as_bytes(problem_.kind.data()));
            if (device_weights_) {
                weights = &device_weights_->buffer();
            } else if (problem_.weights.empty()) {
                flags |= static_cast<int>(lp::PackFlag::unit_weights);
            } else {
                weights = &rec_.transient<Buffer>(lp::make_buffer(context_, count * 2 * sizeof(float)));
                rec_.upload(*weights, std::as_bytes(problem_.weights.data()));
            }
            flags |= static_cast<int>(lp::PackFlag::coef);
        }
        const VkDeviceSize input_bytes = count * static_cast<std::size_t>(channels_) * sizeof(float);
        const Buffer& values = rec_.transient<Buffer>(lp::make_buffer(context_, input_bytes));
        rec_.upload(values, std::as_bytes(problem_.values.data()));
        const Buffer* rhs = &c_.dummy;
        if (!problem_.rhs.empty()) {
            rhs = &rec_.transient<Buffer>(lp::make_buffer(context_, input_bytes));
            rec_.upload(*rhs, std::as_bytes(problem_.rhs.data()));
            flags |= static_cast<int>(lp::PackFlag::rhs);
        }
        auto pack = [&](int mode, const Buffer& initial) {
            lp::WindowPush p = base;
            p.mode = mode;
            lp::run(rec_, lp::pack,
                    {Binding::buffer(*kind, Access::read), Binding::buffer(*weights, Access::read),
                     Binding::buffer(values, Access::read), Binding::buffer(*rhs, Access::read),
                     Binding::buffer(initial, Access::read),
                     Binding::buffer(c_.coef, mode & static_cast<int>(lp::PackFlag::coef) ? Access::read_write : Access::read),
                     Binding::buffer(c_.x, Access::write), Binding::buffer(g(), Access::write)},
                    p, lp::cell_groups(lp::pack.decl, grid_, true), "laplace_pack");
        };
        const int vectors = static_cast<int>(lp::PackFlag::vectors);
        pack(flags | vectors, c_.dummy);
        if (!solving) return;  // c_.valid stays false: no hierarchy was built
        if (!hit_ && c_.mg) c_.mg->record_setup(rec_, c_.coef);
        // ||c||^2 from the solution with 0 at free cells (x as packed without an initial guess); without
        // an initial guess that residual is also the first one.
        residual(false);
        scalars(lp::ScalarsMode::cnorm);
        const Buffer* initial = nullptr;
        if (device_initial_) {
            initial = &device_initial_->buffer();
        } else if (params_.initial) {
            initial = &rec_.transient<Buffer>(lp::make_buffer(context_, input_bytes));
            rec_.upload(*initial, std::as_bytes(params_.initial->data()));
        }
        if (initial) pack((flags & static_cast<int>(lp::PackFlag::rhs)) | vectors | static_cast<int>(lp::PackFlag::initial), *initial);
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
    const Buffer& g() const { return problem_.rhs.empty() ? c_.dummy : c_.g; }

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
                 Binding::buffer(of_x64 ? c_.x64 : c_.x, Access::read),
                 Binding::buffer(c_.r, Access::write),
                 Binding::buffer(c_.partials, Access::write)},
                push0(static_cast<int>(lp::ResidualMode::with_norm), problem_.rhs.empty() ? 0 : 1),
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

    void update(lp::VectorMode mode, const Buffer& a, const Buffer& b, const Buffer& e, const Buffer& r)
    {
        lp::run(rec_, lp::update,
                {Binding::buffer(c_.state, Access::read), Binding::buffer(a, Access::read), Binding::buffer(b, Access::read),
                 Binding::buffer(e, Access::read_write), Binding::buffer(r, Access::read_write)},
                push0(static_cast<int>(mode)), lp::quad_groups(lp::update.decl, grid_), "pcg_update");
    }

    // z = M r_cur (with `fold`: r_cur -= alpha q first, into the other r buffer); `indirect`: skipped
    // once converged (an iteration's work).
    void vcycle(bool fold, bool indirect)
    {
        const Buffer& other = r_cur_ == &c_.r ? c_.r2 : c_.r;
        c_.mg->record_vcycle(rec_, c_.coef, {c_.state, *r_cur_, c_.q, other, c_.z_pre, c_.z, c_.partials}, fold,
                             indirect ? &c_.args : nullptr);
        if (fold) r_cur_ = &other;
    }

    // p = z (+ beta p, and e += alpha p: the previous step), q = A p, into the other p buffer.
    void cg_step(bool first)
    {
        const Buffer& other = p_cur_ == &c_.p ? c_.p2 : c_.p;
        lp::run_groups(rec_, channels_ > 2 ? lp::cg0_c4 : lp::cg0,
                {Binding::buffer(c_.coef, Access::read), Binding::buffer(c_.state, Access::read),
                 Binding::buffer(c_.z, Access::read), Binding::buffer(*p_cur_, Access::read),
                 Binding::buffer(other, Access::write), Binding::buffer(c_.q, Access::write),
                 Binding::buffer(c_.e, Access::read_write), Binding::buffer(c_.partials, Access::write)},
                push0(first ? lp::kPipeFirst : 0, c_.mg->pipe().rows),
                lp::Groups{c_.mg->pipe().groups, first ? nullptr : &c_.args, 0}, "pcg_step");
        p_cur_ = &other;
    }

    // Starts an inner solve A e = r (r holds the true residual) from e = 0; always runs.
    void record_pcg_start(double tolerance, double floor, int max_iterations)
    {
        rec_.fill(c_.e, 0);
        p_cur_ = &c_.p;
        vcycle(false, false);
        scalars(lp::ScalarsMode::init, true, tolerance, floor, max_iterations);
        cg_step(true);
        scalars(lp::ScalarsMode::alpha, true);
    }

    // Iterations, each skipped on the device once the iteration has converged.
    void record_pcg_iterations(int count, int max_iterations)
    {
        for (int i = 0; i < count; ++i) {
            const gpu::TrafficSnapshot before = context_.traffic().snapshot();
            vcycle(true, true);
            scalars(lp::ScalarsMode::beta, true, 0.0, 0.0, max_iterations, true);
            cg_step(false);
            scalars(lp::ScalarsMode::alpha, true, 0.0, 0.0, 0, true);
            iteration_traffic_ = context_.traffic().snapshot() - before;
            ++recorded_;
        }
    }

    // After a chunk in which the iteration stopped: the device ran `counters` of the recorded
    // iterations but the last one's step (it stops in the middle of iteration k, before its
    // conjugate-gradient step). Finds the direction buffer that step left and takes the skipped work
    // out of the traffic counters.
    void sync_stopped_chunk()
    {
        const int executed = static_cast<int>(state_.counters[0]);  // iterations whose beta ran
        const int steps = 1 + std::max(executed - 1, 0);            // conjugate-gradient steps that ran
        p_cur_ = steps % 2 == 1 ? &c_.p2 : &c_.p;
        const int skipped = std::max(recorded_ - executed, 0);
        gpu::TrafficSnapshot t = iteration_traffic_;
        t.dispatches *= static_cast<std::uint64_t>(skipped);
        t.bytes_read *= static_cast<std::uint64_t>(skipped);
        t.bytes_written *= static_cast<std::uint64_t>(skipped);
        context_.traffic().remove(t);
        recorded_ = 0;
    }

    // The last step e += alpha p (r -= alpha q too): the next iteration would have added it.
    void record_pcg_finish() { update(lp::VectorMode::cg_update, *p_cur_, c_.q, c_.e, *r_cur_); }

    double relative() const
    {
        double worst = 0.0;
        for (int c = 0; c < channels_; ++c) {
            const double base = state_.cnorm[c] > 0.0f ? state_.cnorm[c] : 1.0;
            worst = std::max(worst, std::sqrt(std::max(0.0, static_cast<double>(state_.rr0[c])) / base));
        }
        return worst;
    }

    void download_state() { rec_.download(c_.state, std::as_writable_bytes(std::span<lp::State>(&state_, 1))); }

    bool running() const
    {
        return std::any_of(state_.running, state_.running + 4, [](std::uint32_t v) { return v != 0; });
    }

    void run_multigrid(LaplaceReport& report)
    {
        const int max_total = params_.max_iterations > 0 ? params_.max_iterations : 100;
        // Chunks sized to the measured 6 cycles to 1e-5 (or to the cached operator's last solve), so
        // most solves check back once; iterations past convergence are skipped on the device.
        const int first_chunk = params_.check_every > 0 ? params_.check_every : std::clamp(c_.last_iterations + 1, 2, 8);
        const int chunk = params_.check_every > 0 ? params_.check_every : 2;
        const double floor = mixed_ ? kInnerFloor : 0.0;
        const double inner_tol = kInnerMargin * params_.tolerance;
        int total = 0;
        double previous = INFINITY;
        record_setup();
        p_cur_ = &c_.p;
        for (int outer = 0;; ++outer) {
            const int budget = max_total - total;
            recorded_ = 0;
            record_pcg_start(inner_tol, floor, budget);
            int done = std::min(first_chunk, budget);
            record_pcg_iterations(done, budget);
            download_state();
            flush();
            while (running() && done < budget) {
                const int count = std::min(chunk, budget - done);
                record_pcg_iterations(count, budget);
                download_state();
                flush();
                done += count;
            }
            if (!running()) sync_stopped_chunk();
            total += static_cast<int>(state_.counters[0]);
            record_pcg_finish();

            // Apply the correction, then the true residual decides.
            if (mixed_) {
                refine(lp::VectorMode::x64_add);
                record_true_residual(true);
                refine(lp::VectorMode::x64_round);
            } else {
                update(lp::VectorMode::add, c_.e, c_.dummy, c_.x, c_.dummy);
                record_true_residual(false);
            }
            download_state();
            flush();
            const double rel = relative();
            report.relative_residual = rel;
            report.iterations = total;
            if (rel <= params_.tolerance || outer + 1 >= kMaxOuter || total >= max_total || !(rel < 0.5 * previous)) break;
            previous = rel;
        }
        report.converged = report.relative_residual <= params_.tolerance;
        c_.last_iterations = total;
    }

    void run_jacobi(LaplaceReport& report)
    {
        const int max_total = params_.max_iterations > 0 ? params_.max_iterations : 20000;
        const int chunk = std::max(2, (params_.check_every > 0 ? params_.check_every : 100) / 2 * 2);  // even
        record_setup();
        int total = 0;
        const Buffer* cur = &c_.x;
        for (;;) {
            const int count = std::min(chunk, max_total - total);
            for (int i = 0; i < count; ++i) {
                const Buffer& other = cur == &c_.x ? c_.z : c_.x;
                lp::run(rec_, lp::jacobi0,
                        {Binding::buffer(c_.coef, Access::read), Binding::buffer(g(), Access::read),
                         Binding::buffer(*cur, Access::read), Binding::buffer(other, Access::write)},
                        push0(0, problem_.rhs.empty() ? 0 : 1, params_.jacobi_omega), lp::quad_groups(lp::jacobi0.decl, grid_),
                        "jacobi");
                cur = &other;
            }
            total += count;
            if (cur != &c_.x) {  // odd count (only at the cap): bring the iterate home
                rec_.copy(*cur, 0, c_.x, 0, vector_bytes());
                cur = &c_.x;
            }
            record_true_residual(false);
            download_state();
            flush();
            const double rel = relative();
            report.relative_residual = rel;
            report.iterations = total;
            if (rel <= params_.tolerance || total >= max_total || !std::isfinite(rel)) break;
        }
        report.converged = report.relative_residual <= params_.tolerance;
    }

    gpu::Recorder& rec_;
    gpu::Context& context_;
    const LaplaceProblem& problem_;
    const LaplaceParams& params_;
    Box box_;
    const gpu::GpuImage* device_weights_;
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
    int recorded_ = 0;                       // iterations recorded in the current inner solve
    gpu::TrafficSnapshot iteration_traffic_;  // what one recorded iteration adds to the counters
    lp::State state_{};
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

// The bounding box of the non-outside pixels (width 0 when there are none).
Box bounding_box(const LaplaceProblem& problem)
{
    const int w = problem.width(), h = problem.height();
    Box box{w, h, 0, 0};
    int x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (problem.kind.at(x, y) != static_cast<std::uint8_t>(PixelKind::outside))
                box.x0 = std::min(box.x0, x), x1 = std::max(x1, x), box.y0 = std::min(box.y0, y), y1 = std::max(y1, y);
    if (x1 < 0) return {};
    box.width = x1 - box.x0 + 1;
    box.height = y1 - box.y0 + 1;
    return box;
}

}  // namespace

LaplaceReport solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params, gpu::Recorder& rec,
                                const LaplaceDeviceIo& io, std::vector<gpu::PassTime>* pass_times)
{
    check_gpu_solve(problem, params);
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
    const Box box = bounding_box(problem);
    if (box.width == 0) {  // nothing to write
        report.converged = true;
        return report;
    }
    // Without a cache of the caller's, the recording keeps the solver's buffers alive (the copy into
    // io.solution reads them after this returns).
    LaplaceGpuCache& cache = io.cache ? *io.cache : rec.transient<LaplaceGpuCache>();
    GpuSolve solve(rec, gauged.problem, p, box, io.weights, io.weights_key, io.initial, cache, pass_times);
    if (gauged.free_pixels > 0) {
        const LaplaceReport solved = solve.run();
        report.iterations = solved.iterations;
        report.relative_residual = solved.relative_residual;
        report.mixed_precision = solved.mixed_precision;
        report.levels = solved.levels;
        report.converged = solved.converged;
    } else {
        solve.record_setup(false);  // the packed Dirichlet values are the solution
        report.converged = true;
    }
    solve.record_unpad(*io.solution);
    return report;
}

LaplaceResult solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params, gpu::Context& context,
                                std::vector<gpu::PassTime>* pass_times, LaplaceGpuCache* cache)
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
    gpu::Recorder rec(context, pass_times ? 4096u : 0u);
    LaplaceGpuCache local;
    GpuSolve solve(rec, gauged.problem, params, Box{0, 0, problem.width(), problem.height()}, nullptr, 0, nullptr,
                   cache ? *cache : local, pass_times);
    LaplaceResult result;
    result.report = solve.run();
    result.solution = solve.download();
    result.report.free_pixels = gauged.free_pixels;
    result.report.gauge_components = gauged.gauge_components;
    (void)rec.submit();
    return result;
}

LaplaceResult solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params, gpu::Context& context,
                                std::vector<gpu::PassTime>* pass_times)
{
    return solve_laplace_gpu(problem, params, context, pass_times, nullptr);
}

}  // namespace celkit::ops
