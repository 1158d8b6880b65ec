// `celkit bench compose`: the composition's interactive path per step, CPU reference vs GPU backend,
// medians: what the viewer's composition mode pays for a new selection (select, extract, the dense crop)
// and for a moved scribble (a render with every source and selection held, compose/composer.hpp), and
// a whole `celkit compose` of the file without a segmentation cache (cold) for comparison.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include "celkit/compose/composer.hpp"
#include "celkit/segment/extract.hpp"
#include "celkit/segment/select.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

}  // namespace

int run_bench_compose(const std::filesystem::path& file, int repeat)
{
    const compose::Composition c = compose::load_composition(file);
    std::unique_ptr<gpu::Context> context;
    BackendChoice choice;
    const ops::Exec gpu_exec = choice.resolve(context);
    const bool have_gpu = gpu_exec.backend == ops::Backend::gpu;
    std::printf("%s: %zu fragments on a %dx%d canvas\nGPU: %s; CPU single-threaded; medians of %d run(s), ms\n",
                file.string().c_str(), c.fragments.size(), c.width, c.height,
                have_gpu ? context->caps().name.c_str() : "none", repeat);
    std::vector<std::string> rows;
    std::map<std::string, std::vector<double>> cpu, gpu;
    auto run = [&](const ops::Exec& exec, std::map<std::string, std::vector<double>>& into, int r) {
        compose::Composer composer({}, {}, exec);
        auto t = Clock::now();
        for (const compose::FragmentSpec& f : c.fragments) composer.source(f.source);
        into["sources segmented (once)"].push_back(ms_since(t));
        for (std::size_t i = 0; i < c.fragments.size(); ++i) {
            const compose::FragmentSpec& f = c.fragments[i];
            const std::shared_ptr<const compose::Composer::Source> s = composer.source(f.source);
            const std::string name = "fragments[" + std::to_string(i) + "] ";
            t = Clock::now();
            const std::vector<int> regions = segment::select_regions(s->seg, f.select);
            into[name + "select"].push_back(ms_since(t));
            t = Clock::now();
            const segment::Fragment fragment = segment::extract_fragment(s->seg, regions, exec);
            into[name + "extract"].push_back(ms_since(t));
            if (r == 0 && &into == &cpu) rows.insert(rows.end(), {name + "select", name + "extract"});
        }
        composer.render(c, false);  // every extraction held
        t = Clock::now();
        composer.render(c, false);
        into["render, all held (a moved scribble)"].push_back(ms_since(t));
        t = Clock::now();
        compose::render_composition(c, {}, {}, exec);
        into["celkit compose (no cache)"].push_back(ms_since(t));
    };
    if (have_gpu) {
        std::map<std::string, std::vector<double>> warm;
        run(gpu_exec, warm, 1);  // pipeline compilation, first allocations
    }
    for (int r = 0; r < repeat; ++r) {
        const BenchStage stage(file.filename().string(), r + 1, repeat);
        run(ops::Exec::cpu(), cpu, r);
        if (have_gpu) run(gpu_exec, gpu, r);
    }
    rows.insert(rows.begin(), "sources segmented (once)");
    rows.insert(rows.end(), {"render, all held (a moved scribble)", "celkit compose (no cache)"});
    std::printf("\n%-40s %10s %10s\n", "step", "CPU ms", "GPU ms");
    for (const std::string& n : rows) {
        char g[32] = "n/a";
        if (have_gpu) std::snprintf(g, sizeof g, "%.1f", median(gpu[n]));
        std::printf("%-40s %10.1f %10s\n", n.c_str(), median(cpu[n]), g);
    }
    std::fflush(stdout);
    return 0;
}

}  // namespace celkit::cli
