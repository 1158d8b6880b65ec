// `celkit bench segment`: the segmentation pipeline per stage on a generated cartoon
// (tools/segment_cartoon.hpp), CPU reference vs GPU backend, medians. Only the sigma fit and the dense
// outline inputs run on the GPU; the other stages are the same CPU code on both rows.
#include <cstdio>
#include <map>
#include <memory>

#include "celkit/segment/segment.hpp"
#include "bench_stages.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "segment_cartoon.hpp"

namespace celkit::cli {

int run_bench_segment(const std::vector<std::pair<int, int>>& sizes, int repeat)
{
    std::unique_ptr<gpu::Context> context;
    BackendChoice choice;
    const ops::Exec gpu_exec = choice.resolve(context);
    const bool have_gpu = gpu_exec.backend == ops::Backend::gpu;
    std::printf("GPU: %s; CPU single-threaded; medians of %d run(s), ms per stage\n",
                have_gpu ? context->caps().name.c_str() : "none", repeat);
    for (auto [w, h] : sizes) {
        sample::CartoonOptions options;
        options.width = w;
        options.height = h;
        const ImageF image = sample::make_cartoon(options, sample::default_cartoon_shapes()).image;
        std::vector<std::string> names;
        std::map<std::string, std::vector<double>> cpu, gpu;
        double sigma = 0.0;
        std::size_t regions = 0;
        auto run = [&](const ops::Exec& exec, std::map<std::string, std::vector<double>>& into) {
            const segment::Segmentation s = segment::segment(image, {}, exec);
            into["total"].push_back(add_stage_times(s.times, names, into));
            sigma = s.sigma;
            regions = s.regions.size();
        };
        if (have_gpu) {
            std::map<std::string, std::vector<double>> warm;
            run(gpu_exec, warm);  // pipeline compilation, first allocations
        }
        for (int r = 0; r < repeat; ++r) {
            const BenchStage stage(std::to_string(w) + "x" + std::to_string(h), r + 1, repeat);
            run(ops::Exec::cpu(), cpu);
            if (have_gpu) run(gpu_exec, gpu);
        }
        names.push_back("total");
        std::printf("\n%dx%d (dense %dx%d), sigma %.2f, %zu regions\n%-24s %10s %10s\n", w, h, 4 * w, 4 * h, sigma,
                    regions, "stage", "CPU ms", "GPU ms");
        for (const std::string& n : names) {
            char g[32] = "n/a";
            if (have_gpu) std::snprintf(g, sizeof g, "%.1f", median(gpu[n]));
            std::printf("%-24s %10.1f %10s\n", n.c_str(), median(cpu[n]), g);
        }
        std::fflush(stdout);
    }
    return 0;
}

}  // namespace celkit::cli
