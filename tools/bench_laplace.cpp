// `celkit bench laplace`: the Laplace solvers side by side on a cartoon-like domain (overlapping
// regions in depth order; silhouette pixels Dirichlet with the 2D outward normal as in Lumo, occluded
// borders cut, background outside; 2 channels like a normal field): Eigen direct, Eigen CG, GPU
// Jacobi (capped), GPU multigrid cold and warm (from the previous frame's solution, the regions moved
// by one pixel). Medians of --repeat runs; the device's copy bandwidth (a compute copy kernel) from
// the same run is the yardstick for the full-resolution passes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/kernels.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/laplace.hpp"
#include "commands.hpp"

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

        // Copy bandwidth, 16 bytes per cell: vkCmdCopyBuffer, and the compute copy kernel that is the
        // yardstick for the solver's passes (same access pattern: one vec4 per invocation).
        const VkDeviceSize bytes = VkDeviceSize{static_cast<std::uint32_t>(w * h)} * 16;
        std::vector<double> copy_ms, kernel_ms;
        {
            const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                             VK_BUFFER_USAGE_TRANSFER_DST_BIT;
            gpu::Buffer a(context, bytes, usage, gpu::MemoryUsage::device_local),
                b(context, bytes, usage, gpu::MemoryUsage::device_local);
            const auto count = static_cast<std::uint32_t>(bytes / 16), row = 4096u;
            const gpu::kernels::CopyPush push{static_cast<std::int32_t>(count), static_cast<std::int32_t>(row)};
            for (int r = 0; r < repeat + 1; ++r) {
                gpu::Recorder rec(context);
                rec.fill(a, 0);
                rec.copy(a, 0, b, 0, bytes);
                rec.dispatch(gpu::kernels::copy_vec4,
                             {gpu::Binding::buffer(a, gpu::Access::read), gpu::Binding::buffer(b, gpu::Access::write)},
                             push, gpu::groups_for(gpu::kernels::copy_vec4, row, (count + row - 1) / row), "copy_vec4");
                const auto t = rec.submit();
                if (r > 0 && t.size() == 3) {
                    copy_ms.push_back(t[1].gpu_ms);
                    kernel_ms.push_back(t[2].gpu_ms);
                }
            }
        }
        auto gbs_of = [&](const std::vector<double>& ms) {
            return ms.empty() ? 0.0 : 2.0 * static_cast<double>(bytes) / (median(ms) * 1e6);
        };
        const double copy_gbs = gbs_of(kernel_ms), transfer_gbs = gbs_of(copy_ms);

        std::vector<Row> rows;
        auto measure = [&](const std::string& name, const std::function<ops::LaplaceResult()>& solve) {
            std::vector<double> ms;
            ops::LaplaceResult last;
            for (int r = 0; r < repeat; ++r) {
                const auto t0 = std::chrono::steady_clock::now();
                last = solve();
                ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            }
            rows.push_back(
                {name, median(ms), last.report.iterations, last.report.relative_residual, last.report.converged});
            std::fflush(stdout);
        };
        std::map<std::string, std::vector<double>> pass_ms;
        ops::LaplaceResult cold;
        if (wants("multigrid")) {
            measure("gpu multigrid (cold)", [&] {
                std::vector<gpu::PassTime> times;
                cold = ops::solve_laplace_gpu(frame0, {}, context, &times);
                std::map<std::string, double> sum;
                for (const auto& t : times) sum[t.name] += t.gpu_ms;
                for (const auto& [n, v] : sum) pass_ms[n].push_back(v);
                pass_ms["#cycles"].push_back(cold.report.iterations);
                return cold;
            });
            measure("gpu multigrid (warm)",
                    [&] { return ops::solve_laplace_gpu(frame1, {.initial = &cold.solution}, context); });
        }
        if (wants("jacobi"))
            measure("gpu jacobi (capped 2000)", [&] {
                return ops::solve_laplace_gpu(frame0, {.method = ops::LaplaceMethod::jacobi, .max_iterations = 2000},
                                              context);
            });
        if (wants("direct"))
            measure("eigen direct (LDLT)",
                    [&] { return ops::solve_laplace_cpu(frame0, {.method = ops::LaplaceMethod::direct}); });
        if (wants("cg"))
            measure("eigen cg (capped 2000)", [&] {
                return ops::solve_laplace_cpu(frame0, {.method = ops::LaplaceMethod::cg, .max_iterations = 2000});
            });

        const double ref = rows.empty() ? 1.0 : rows.front().ms;
        std::printf("%-26s %12s %8s %12s %10s %14s\n", "method", "time ms", "iters", "residual", "converged",
                    "time / mg cold");
        for (const Row& r : rows)
            std::printf("%-26s %12.1f %8d %12.2e %10s %13.1fx\n", r.name.c_str(), r.ms, r.iterations, r.residual,
                        r.converged ? "yes" : "no", r.ms / ref);
        if (!pass_ms.empty() && caps.timestamps) {
            const double cycles = std::max(1.0, median(pass_ms["#cycles"]));
            std::printf(
                "multigrid GPU time by pass (cold, median, per solve); copy bandwidth: %.1f GB/s by the copy "
                "kernel (the yardstick below), %.1f GB/s by vkCmdCopyBuffer\n",
                copy_gbs, transfer_gbs);
            const double n = static_cast<double>(w) * h;
            // Bytes a pass must move at least (2 channels, 4 B per value): the five coefficient
            // planes (20 B per cell) and each vector it reads or writes once; a red-black half sweep
            // stores half of x.
            const std::map<std::string, double> pass_bytes{{"mg_smooth_l0", n * (20 + 2 * (4 + 4 + 2))},
                                                           {"pcg_apply", n * (20 + 2 * 8)},
                                                           {"mg_residual_l0", n * (20 + 2 * 12)}};
            for (const auto& [name, v] : pass_ms) {
                if (name[0] == '#') continue;
                const double ms = median(v);
                std::printf("  %-18s %10.2f ms", name.c_str(), ms);
                const auto it = pass_bytes.find(name);
                if (it != pass_bytes.end() && ms > 0.0) {
                    // mg_smooth_l0 runs 2 (pre + post) x sweeps x 2 half sweeps per cycle, the others once.
                    const ops::LaplaceParams defaults;
                    const double per_cycle =
                        name == "mg_smooth_l0" ? 2.0 * (defaults.pre_smooth + defaults.post_smooth) : 1.0;
                    const double per_pass = ms / (cycles * per_cycle);
                    const double gbs = it->second / (per_pass * 1e6);
                    std::printf("  %.2f ms/pass, %.1f GB/s = %.0f%% of copy", per_pass, gbs, 100.0 * gbs / copy_gbs);
                }
                std::printf("\n");
            }
        }
    }
    return 0;
}

}  // namespace celkit::cli
