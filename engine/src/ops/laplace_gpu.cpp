// GPU Laplace solver (ops/laplace.hpp): the host and device-resident entries and the solver cache.
// The solve itself: laplace_gpu_solve.cpp (conjugate gradients and refinement) around
// laplace_multigrid.cpp (the hierarchy and the V-cycle).
#include <algorithm>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/laplace.hpp"
#include "laplace_gpu_solve.hpp"

namespace celkit::ops {

LaplaceGpuCache::LaplaceGpuCache() : impl_(std::make_unique<Impl>()) {}
LaplaceGpuCache::~LaplaceGpuCache() = default;
LaplaceGpuCache::LaplaceGpuCache(LaplaceGpuCache&&) noexcept = default;
LaplaceGpuCache& LaplaceGpuCache::operator=(LaplaceGpuCache&&) noexcept = default;
int LaplaceGpuCache::setups() const
{
    return impl_->setups;
}
LaplaceGpuCache::Impl& LaplaceGpuCache::impl()
{
    return *impl_;
}

namespace {

// What every GPU entry refuses before any work.
void check_gpu_params(const LaplaceParams& params)
{
    if (params.method != LaplaceMethod::multigrid && params.method != LaplaceMethod::jacobi)
        throw InvalidArgument(std::string("laplace: method ") + laplace_method_name(params.method) +
                              " runs on the CPU backend (GPU: multigrid or jacobi)");
    if (!(params.tolerance > 0.0)) throw InvalidArgument("laplace: tolerance must be positive");
}

void check_gpu_solve(const LaplaceProblem& problem, const LaplaceParams& params)
{
    validate(problem);
    check_gpu_params(params);
}

// The solver's part of a report.
void take_solve(LaplaceReport& report, const LaplaceReport& solved)
{
    report.iterations = solved.iterations;
    report.relative_residual = solved.relative_residual;
    report.mixed_precision = solved.mixed_precision;
    report.levels = solved.levels;
    report.converged = solved.converged;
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
            throw InvalidArgument(std::string("laplace: the device ") + what + " image must be " + std::to_string(w) +
                                  "x" + std::to_string(h) + " with " + std::to_string(min_channels) +
                                  (min_channels == max_channels ? "" : "+") + " channels");
    };
    if (!io.solution) throw InvalidArgument("laplace: the device-resident solve needs a solution image");
    fits(io.weights, 2, 2, "weights");
    fits(io.initial, channels, channels, "initial");
    fits(io.solution, channels, 4, "solution");
    const ImageF* host_initial = io.initial ? nullptr : params.initial;
    if (host_initial &&
        (host_initial->width() != w || host_initial->height() != h || host_initial->channels() != channels))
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
    const Level0Source source{w,       h, channels, &gauged.problem, nullptr, io.weights ? &io.weights->buffer() : nullptr,
                              nullptr, io.weights_key};
    GpuSolve solve(rec, source, p, box, io.initial, cache, pass_times);
    if (gauged.free_pixels > 0) {
        take_solve(report, solve.run());
    } else {
        solve.record_dirichlet_only();  // the packed Dirichlet values are the solution
        report.converged = true;
    }
    solve.record_unpad(*io.solution);
    return report;
}

LaplaceReport solve_laplace_gpu(const LaplaceDeviceProblem& problem, const LaplaceParams& params, gpu::Recorder& rec,
                                const LaplaceDeviceIo& io, std::vector<gpu::PassTime>* pass_times)
{
    const int w = problem.width, h = problem.height, channels = problem.channels;
    if (w <= 0 || h <= 0 || channels < 1 || channels > 4)
        throw InvalidArgument("laplace: a device problem needs a size and 1 to 4 channels");
    check_gpu_params(params);
    const auto cells = static_cast<VkDeviceSize>(w) * static_cast<VkDeviceSize>(h);
    auto image = [&](const gpu::GpuImage* g, int min_channels, int max_channels, const char* what) {
        if (!g || g->width() != w || g->height() != h || g->channels() < min_channels || g->channels() > max_channels)
            throw InvalidArgument(std::string("laplace: the device problem's ") + what + " image must be " +
                                  std::to_string(w) + "x" + std::to_string(h) + " with " +
                                  std::to_string(min_channels) + (min_channels == max_channels ? "" : "+") +
                                  " channels");
    };
    if (!problem.kinds || problem.kinds->size() < (cells + 3) / 4 * 4)
        throw InvalidArgument("laplace: the device problem's kinds need one byte per pixel");
    image(problem.weights, 2, 2, "weights");
    image(problem.values, channels, channels, "values");
    image(io.solution, channels, 4, "solution");
    if (io.initial) image(io.initial, channels, channels, "initial");
    if (params.initial) throw InvalidArgument("laplace: a device problem takes its initial guess on the device");
    if (problem.x0 < 0 || problem.y0 < 0 || problem.box_width < 0 || problem.box_height < 0 ||
        problem.x0 + problem.box_width > w || problem.y0 + problem.box_height > h)
        throw InvalidArgument("laplace: the device problem's box leaves the frame");
    LaplaceReport report;
    report.method = params.method;
    report.free_pixels = report.gauge_components = -1;
    if (problem.box_width == 0 || problem.box_height == 0) {
        report.converged = true;
        return report;
    }
    LaplaceGpuCache& cache = io.cache ? *io.cache : rec.transient<LaplaceGpuCache>();
    const Level0Source source{w, h, channels, nullptr, problem.kinds, &problem.weights->buffer(),
                              &problem.values->buffer(), problem.key};
    GpuSolve solve(rec, source, params, Box{problem.x0, problem.y0, problem.box_width, problem.box_height}, io.initial,
                   cache, pass_times);
    if (io.deferred && solve.run_deferred(io.deferred)) {
        io.deferred->free_pixels = io.deferred->gauge_components = -1;
        solve.record_unpad(*io.solution);
        return *io.deferred;
    }
    take_solve(report, solve.run());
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
    const Level0Source source{problem.width(), problem.height(), problem.channels(), &gauged.problem};
    GpuSolve solve(rec, source, params, Box{0, 0, problem.width(), problem.height()}, nullptr, cache ? *cache : local,
                   pass_times);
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
