// `celkit bench laplace`: the Laplace solvers side by side on a cartoon-like domain (overlapping
// regions in depth order; silhouette pixels Dirichlet with the 2D outward normal as in Lumo, occluded
// borders cut, background outside; 2 channels like a normal field): Eigen direct, Eigen CG, GPU
// Jacobi (capped), GPU multigrid cold, with the hierarchy cached (same operator, new values: the second
// channel, a light change) and warm (from the previous frame's solution, the regions moved by one
// pixel). Medians of --repeat runs. The traffic model (bench_model.hpp) prints each GPU solve's
// dispatches, submits and bytes with its modelled time here and on an H100-class card; the device's
// copy bandwidth from the same run is the yardstick for the full-resolution passes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "bench_model.hpp"
#include "celkit/gpu/context.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/laplace.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

// Seven discs, later ones in front; `shift` moves them (the next frame).
ops::LaplaceProblem cartoon_domain(int w, int h, int shift)
{
    struct Disc {
        float cx, cy, r;
    };
    const float s = static_cast<float>(std::min(w, h));
    std::vector<Disc> discs;
    for (int k = 0; k < 7; ++k) {
        const float a = 0.9f * static_cast<float>(k);
        discs.push_back(
            {0.5f * static_cast<float>(w) + 0.28f * s * std::cos(a) + static_cast<float>(shift * (k % 3 - 1)),
             0.5f * static_cast<float>(h) + 0.25f * s * std::sin(1.3f * a) + static_cast<float>(shift),
             s * (0.16f + 0.03f * static_cast<float>(k % 4))});
    }
    ImageI32 label(w, h, 1, -1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < static_cast<int>(discs.size()); ++k) {
                const float dx = static_cast<float>(x) - discs[k].cx, dy = static_cast<float>(y) - discs[k].cy;
                if (dx * dx + dy * dy < discs[k].r * discs[k].r) label.at(x, y) = k;  // later = nearer
            }
    ops::LaplaceProblem p = ops::make_laplace_problem(w, h, 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int k = label.at(x, y);
            if (k < 0) {
                p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::outside);
                continue;
            }
            bool silhouette = false;
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int d = 0; d < 4; ++d) {
                if (nx[d] < 0 || ny[d] < 0 || nx[d] >= w || ny[d] >= h) continue;
                const int q = label.at(nx[d], ny[d]);
                if (q != k && q < k) silhouette = true;  // neighbour farther (or background): our outline
            }
            if (x + 1 < w && label.at(x + 1, y) != k) p.weights.at(x, y, 0) = 0.0f;  // region borders cut
            if (y + 1 < h && label.at(x, y + 1) != k) p.weights.at(x, y, 1) = 0.0f;
            if (silhouette) {
                const float dx = static_cast<float>(x) - discs[k].cx, dy = static_cast<float>(y) - discs[k].cy;
                const float len = std::max(1e-6f, std::sqrt(dx * dx + dy * dy));
                p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::dirichlet);
                p.values.at(x, y, 0) = dx / len;
                p.values.at(x, y, 1) = dy / len;
            }
        }
    return p;
}

struct Row {
    std::string name;
    double ms = 0.0;
    int iterations = 0;
    double residual = 0.0;
    bool converged = false;
    bool gpu = false;
    gpu::TrafficSnapshot traffic;  // of the last run
};

// Per pass name: total GPU ms and bytes over one solve, and how many dispatches.
struct PassSum {
    double ms = 0.0;
    double bytes = 0.0;
    int count = 0;
};

}  // namespace

int run_bench_laplace(const std::vector<std::pair<int, int>>& sizes, int repeat,
                      const std::vector<std::string>& methods)
{
    auto wants = [&](const char* m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };
    gpu::Context context;
    const auto& caps = context.caps();
    std::printf("device: %s; tolerance 1e-5 (relative L2 residual, max over 2 channels), medians of %d run(s)\n",
                caps.name.c_str(), repeat);
    for (auto [w, h] : sizes) {
        const ops::LaplaceProblem frame0 = cartoon_domain(w, h, 0), frame1 = cartoon_domain(w, h, 1);
        const auto gauged = ops::apply_gauge(frame0, nullptr);
        std::printf("\n%dx%d: %d free pixels, %d gauge components\n", w, h, gauged.free_pixels,
                    gauged.gauge_components);
        const MeasuredDevice device =
            measure_device(context, VkDeviceSize{static_cast<std::uint32_t>(w * h)} * 16, repeat);

        std::vector<Row> rows;
        auto measure = [&](const std::string& name, bool on_gpu, const std::function<ops::LaplaceResult()>& solve) {
            std::vector<double> ms;
            ops::LaplaceResult last;
            gpu::TrafficSnapshot traffic;
            for (int r = 0; r < repeat; ++r) {
                const BenchStage stage(std::to_string(w) + "x" + std::to_string(h) + " " + name, r + 1, repeat);
                const gpu::TrafficSnapshot before = context.traffic().snapshot();
                const auto t0 = std::chrono::steady_clock::now();
                last = solve();
                ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                traffic = context.traffic().snapshot() - before;
            }
            rows.push_back({name, median(ms), last.report.iterations, last.report.relative_residual,
                            last.report.converged, on_gpu, traffic});
            std::fflush(stdout);
        };
        std::map<std::string, std::vector<PassSum>> passes;  // per pass name, one entry per cold run
        ops::LaplaceResult cold;
        if (wants("multigrid")) {
            // The table's cold row runs without timestamps (they cost lavapipe 3-7%); the per-pass
            // breakdown comes from as many timestamped cold solves after it.
            measure("gpu multigrid (cold)", true, [&] { return cold = ops::solve_laplace_gpu(frame0, {}, context); });
            for (int r = 0; r < repeat && caps.timestamps; ++r) {
                const BenchStage stage(std::to_string(w) + "x" + std::to_string(h) + " multigrid by pass", r + 1, repeat);
                std::vector<gpu::PassTime> times;
                (void)ops::solve_laplace_gpu(frame0, {}, context, &times);
                std::map<std::string, PassSum> sum;
                for (const auto& t : times) {
                    PassSum& s = sum[t.name];
                    s.ms += t.gpu_ms;
                    s.bytes += static_cast<double>(t.bytes);
                    ++s.count;
                }
                for (const auto& [n, v] : sum) passes[n].push_back(v);
            }
            ops::LaplaceGpuCache cache;
            (void)ops::solve_laplace_gpu(frame0, {}, context, nullptr, &cache);
            ops::LaplaceProblem relit = frame0;  // same operator, new Dirichlet values
            for (float& v : relit.values.data()) v = -v;
            measure("gpu multigrid (cached)", true,
                    [&] { return ops::solve_laplace_gpu(relit, {}, context, nullptr, &cache); });
            measure("gpu multigrid (warm)", true,
                    [&] { return ops::solve_laplace_gpu(frame1, {.initial = &cold.solution}, context); });
        }
        if (wants("jacobi"))
            measure("gpu jacobi (capped 2000)", true, [&] {
                return ops::solve_laplace_gpu(frame0, {.method = ops::LaplaceMethod::jacobi, .max_iterations = 2000},
                                              context);
            });
        if (wants("direct"))
            measure("eigen direct (LDLT)", false,
                    [&] { return ops::solve_laplace_cpu(frame0, {.method = ops::LaplaceMethod::direct}); });
        if (wants("cg"))
            measure("eigen cg (capped 2000)", false, [&] {
                return ops::solve_laplace_cpu(frame0, {.method = ops::LaplaceMethod::cg, .max_iterations = 2000});
            });

        double direct_ms = 0.0;
        for (const Row& r : rows)
            if (r.name.rfind("eigen direct", 0) == 0) direct_ms = r.ms;
        std::printf("%-26s %12s %8s %12s %10s %14s\n", "method", "time ms", "iters", "residual", "converged",
                    direct_ms > 0.0 ? "time / direct" : "");
        for (const Row& r : rows) {
            std::printf("%-26s %12.1f %8d %12.2e %10s", r.name.c_str(), r.ms, r.iterations, r.residual,
                        r.converged ? "yes" : "no");
            if (direct_ms > 0.0) std::printf(" %13.2fx", r.ms / direct_ms);
            std::printf("\n");
        }
        std::printf(
            "\ncopy bandwidth %.1f GB/s (compute copy kernel; vkCmdCopyBuffer %.1f GB/s), %.1f us per dependent "
            "dispatch; model = bytes / bandwidth + dispatches x overhead\n",
            device.model.bandwidth_gbs, device.transfer_gbs, device.model.dispatch_us);
        print_traffic_header();
        for (const Row& r : rows)
            if (r.gpu) print_traffic_row(r.name, r.traffic, r.ms, device.model);
        if (!passes.empty() && caps.timestamps) {
            std::printf("multigrid GPU time by pass (cold, timestamped solves, medians per solve)\n%-20s %10s %8s %10s %10s %8s\n", "pass",
                        "ms", "count", "MB", "GB/s", "of copy");
            for (const auto& [name, runs] : passes) {
                std::vector<double> ms, mb;
                for (const PassSum& p : runs) ms.push_back(p.ms), mb.push_back(p.bytes / 1e6);
                const double t = median(ms), m = median(mb);
                const double gbs = t > 0.0 ? m / t : 0.0;  // MB / ms = GB/s
                std::printf("%-20s %10.2f %8d %10.1f", name.c_str(), t, runs.front().count, m);
                if (m > 0.0) std::printf(" %10.2f %7.0f%%", gbs, 100.0 * gbs / device.model.bandwidth_gbs);
                std::printf("\n");
            }
        }
    }
    return 0;
}

}  // namespace celkit::cli
