// GpuSolve's iterations (laplace_gpu_solve_impl.hpp): conjugate gradients preconditioned by one
// multigrid V-cycle per iteration (laplace_multigrid.hpp), wrapped in iterative refinement: each outer
// step computes the true residual (in fp64 where the device has shaderFloat64) and solves for a
// correction in fp32; below params.fp32_floor the solution itself is accumulated in fp64 (mixed
// precision). Damped Jacobi is the baseline method.
#include "laplace_gpu_solve_impl.hpp"

namespace celkit::ops {

// z = M r_cur (with `fold`: r_cur -= alpha A p first, into the other r buffer); `indirect`: skipped
// once converged (an iteration's work).
void GpuSolve::Impl::vcycle(bool fold, bool indirect)
{
    const Buffer& other = r_cur_ == &c_.r ? c_.r2 : c_.r;
    c_.mg->record_vcycle(rec_, c_.coef, {c_.state, *r_cur_, *p_cur_, other, c_.z_pre, c_.z, c_.partials}, fold,
                         indirect ? &c_.args : nullptr);
    if (fold) r_cur_ = &other;
}

// p = z (+ beta p, and e += alpha p: the previous step) into the other p buffer, and p.(A p).
void GpuSolve::Impl::cg_step(bool first)
{
    const Buffer& other = p_cur_ == &c_.p ? c_.p2 : c_.p;
    lp::run_groups(rec_, channels_ > 2 ? lp::cg0_c4 : lp::cg0,
                   {Binding::buffer(c_.coef, Access::read), Binding::buffer(c_.state, Access::read),
                    Binding::buffer(c_.z, Access::read), Binding::buffer(*p_cur_, Access::read),
                    Binding::buffer(other, Access::write), Binding::buffer(c_.e, Access::read_write),
                    Binding::buffer(c_.partials, Access::write), Binding::buffer(c_.mg->active0(), Access::read)},
                   push0(first ? lp::kPipeFirst : 0, c_.mg->pipe().rows),
                   lp::Groups{c_.mg->pipe().groups, first ? nullptr : &c_.args, 0}, "pcg_step");
    p_cur_ = &other;
}

// Starts an inner solve A e = r (r holds the true residual) from e = 0; always runs.
void GpuSolve::Impl::record_pcg_start(double tolerance, double floor, int max_iterations)
{
    rec_.fill(c_.e, 0);
    p_cur_ = &c_.p;
    vcycle(false, false);
    scalars(lp::ScalarsMode::init, true, tolerance, floor, max_iterations);
    cg_step(true);
    scalars(lp::ScalarsMode::alpha, true);
}

// Iterations, each skipped on the device once the iteration has converged.
void GpuSolve::Impl::record_pcg_iterations(int count, int max_iterations)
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
void GpuSolve::Impl::sync_stopped_chunk()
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

double GpuSolve::Impl::relative() const
{
    double worst = 0.0;
    for (int c = 0; c < channels_; ++c) {
        const double base = state_.cnorm[c] > 0.0f ? state_.cnorm[c] : 1.0;
        worst = std::max(worst, std::sqrt(std::max(0.0, static_cast<double>(state_.rr0[c])) / base));
    }
    return worst;
}

bool GpuSolve::Impl::running() const
{
    return std::any_of(state_.running, state_.running + 4, [](std::uint32_t v) { return v != 0; });
}

// Submits what is recorded (the true residual last) and reads the state: the relative residual.
double GpuSolve::Impl::read_residual(LaplaceReport& report, int iterations)
{
    download_state();
    flush();
    report.relative_residual = relative();
    report.iterations = iterations;
    return report.relative_residual;
}

void GpuSolve::Impl::run_multigrid(LaplaceReport& report)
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
            update(lp::VectorMode::add, c_.e, c_.dummy, c_.x);
            record_true_residual(false);
        }
        const double rel = read_residual(report, total);
        if (rel <= params_.tolerance || outer + 1 >= kMaxOuter || total >= max_total || !(rel < 0.5 * previous)) break;
        previous = rel;
    }
    report.converged = report.relative_residual <= params_.tolerance;
    c_.last_iterations = total;
}

bool GpuSolve::Impl::can_defer() const
{
    return params_.method == LaplaceMethod::multigrid && !mixed_;
}

// The whole solve for the caller's one submit: a budget of iterations sized to the cached operator's
// last solve (the device skips those past convergence), the last step on the device's own count, the
// correction, the true residual and the state's download; the report is completed after that submit.
void GpuSolve::Impl::run_deferred(LaplaceReport* out)
{
    const int max_total = params_.max_iterations > 0 ? params_.max_iterations : 100;
    const int budget = std::min(std::clamp(c_.last_iterations + 2, 4, 10), max_total);
    record_setup();
    p_cur_ = &c_.p;
    recorded_ = 0;
    record_pcg_start(kInnerMargin * params_.tolerance, 0.0, budget);
    record_pcg_iterations(budget, budget);
    update(lp::VectorMode::cg_finish_either, c_.p, c_.p2, c_.e);
    update(lp::VectorMode::add, c_.e, c_.dummy, c_.x);
    record_true_residual(false);
    auto state = std::make_shared<lp::State>();
    rec_.download(c_.state, std::as_writable_bytes(std::span<lp::State>(state.get(), 1)));
    LaplaceGpuCache::Impl* cache = &c_;
    gpu::TrafficCounters* traffic = &context_.traffic();
    const gpu::TrafficSnapshot per_iteration = iteration_traffic_;
    const bool setup = setup_recorded_;
    const int channels = channels_;
    const double tolerance = params_.tolerance;
    *out = LaplaceReport{};
    out->method = params_.method;
    out->levels = c_.mg ? c_.mg->levels() : 1;
    out->iterations = -1;  // until the submit
    rec_.after_submit([=] {
        const int executed = static_cast<int>(state->counters[0]);
        gpu::TrafficSnapshot skipped = per_iteration;
        const auto n = static_cast<std::uint64_t>(std::max(budget - executed, 0));
        skipped.dispatches *= n, skipped.bytes_read *= n, skipped.bytes_written *= n;
        traffic->remove(skipped);
        double worst = 0.0;
        for (int c = 0; c < channels; ++c) {
            const double base = state->cnorm[c] > 0.0f ? state->cnorm[c] : 1.0;
            worst = std::max(worst, std::sqrt(std::max(0.0, static_cast<double>(state->rr0[c])) / base));
        }
        out->iterations = executed;
        out->relative_residual = worst;
        out->converged = worst <= tolerance;
        cache->last_iterations = executed;
        if (setup) cache->valid = true;
    });
}

void GpuSolve::Impl::run_jacobi(LaplaceReport& report)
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
                    push0(0, in_.has_rhs() ? 1 : 0, params_.jacobi_omega), lp::quad_groups(lp::jacobi0.decl, grid_),
                    "jacobi");
            cur = &other;
        }
        total += count;
        if (cur != &c_.x) {  // odd count (only at the cap): bring the iterate home
            rec_.copy(*cur, 0, c_.x, 0, vector_bytes());
            cur = &c_.x;
        }
        record_true_residual(false);
        const double rel = read_residual(report, total);
        if (rel <= params_.tolerance || total >= max_total || !std::isfinite(rel)) break;
    }
    report.converged = report.relative_residual <= params_.tolerance;
}

}  // namespace celkit::ops
