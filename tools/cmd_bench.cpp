// `celkit bench`: options and the entry of every bench (filters: bench_filters.cpp; laplace, distance,
// paint, render, animation, segment, vectorize: bench_*.cpp).
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bench_filters.hpp"
#include "bundled.hpp"
#include "commands.hpp"

namespace celkit::cli {

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

namespace {

struct BenchOptions {
    std::string what;
    std::vector<std::string> sizes{"720x576", "2048x2048"};
    int repeat = 5;
    float sigma = 2.0f;
    std::vector<std::string> methods{"multigrid", "jacobi", "direct", "cg"};
    int frames = 0;                                          // animation: frames 1..N of the sample; 0 = all
    std::vector<std::string> images{sample_cartoon().string()};  // vectorize: before the generated sizes
    // compose: the bundled composition (beside the bundled cartoon, in the source tree or installed)
    std::string composition = (sample_cartoon().parent_path().parent_path() / "samples" / "beethoven" / "composition.json").string();
    BackendChoice backend;
};

std::pair<int, int> parse_size(const std::string& s)
{
    int w = 0, h = 0;
    char x = 0;
    std::istringstream in(s);
    if (!(in >> w >> x >> h) || x != 'x' || w <= 0 || h <= 0 || w > 16384 || h > 16384)
        throw InvalidArgument("--sizes: '" + s + "' is not WIDTHxHEIGHT (1..16384)");
    return {w, h};
}

int run_bench_what(const BenchOptions& o);

// Every bench ends with the process's peak resident memory: one size per run gives that size's peak.
int run_bench(const BenchOptions& o)
{
    const int rc = run_bench_what(o);
    rusage usage{};
    if (::getrusage(RUSAGE_SELF, &usage) == 0)
        std::printf("\npeak resident memory (max RSS) of this bench: %.0f MB\n",
                    static_cast<double>(usage.ru_maxrss) / 1024.0);  // Linux: kilobytes
    return rc;
}

int run_bench_what(const BenchOptions& o)
{
    if (o.what == "animation") return run_bench_animation(o.frames, o.repeat);
    if (o.what == "compose") return run_bench_compose(o.composition, o.repeat);
    if (o.what != "filters") {
        std::vector<std::pair<int, int>> sizes;
        for (const std::string& s : o.sizes) sizes.push_back(parse_size(s));
        if (o.what == "laplace") return run_bench_laplace(sizes, o.repeat, o.methods);
        if (o.what == "distance") return run_bench_distance(sizes, o.repeat);
        if (o.what == "render") return run_bench_render(sizes, o.repeat);
        if (o.what == "segment") return run_bench_segment(sizes, o.repeat);
        if (o.what == "vectorize") {
            std::vector<std::string> images;
            for (const std::string& i : o.images) {
                // The default is the bundled cartoon, which a moved binary may lack.
                if (i == sample_cartoon().string() && !std::filesystem::exists(i)) {
                    std::printf("(bundled cartoon %s not found: skipped)\n", i.c_str());
                    continue;
                }
                if (i != "none") images.push_back(i);
            }
            return run_bench_vectorize(images, sizes, o.repeat);
        }
        return run_bench_paint(sizes, o.repeat);
    }
    std::unique_ptr<gpu::Context> context;
    const ops::Exec gpu_exec = o.backend.resolve(context);
    if (gpu_exec.backend != ops::Backend::gpu) throw Error("bench needs a Vulkan device (none found)");
    std::vector<std::pair<int, int>> sizes;
    for (const std::string& s : o.sizes) sizes.push_back(parse_size(s));
    return run_bench_filters(sizes, o.repeat, o.sigma, *context);
}

}  // namespace

Command add_bench_command(CLI::App& app)
{
    auto o = std::make_shared<BenchOptions>();
    CLI::App* cmd = app.add_subcommand("bench", "Benchmarks: CPU reference vs GPU, medians");
    cmd->add_option("what", o->what, "filters | laplace | distance | paint | render | animation | segment | vectorize | compose")
        ->required()
        ->check(
            CLI::IsMember({"filters", "laplace", "distance", "paint", "render", "animation", "segment", "vectorize", "compose"}));
    cmd->add_option("--sizes", o->sizes, "image sizes WIDTHxHEIGHT")->delimiter(',')->capture_default_str();
    cmd->add_option("--repeat", o->repeat, "runs per measurement (median reported)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--sigma", o->sigma, "sigma of gaussian and log; log4x uses sigma/2")->capture_default_str();
    cmd->add_option("--methods", o->methods, "laplace: direct, cg, jacobi, multigrid")
        ->delimiter(',')
        ->check(CLI::IsMember({"direct", "cg", "jacobi", "multigrid"}))
        ->capture_default_str();
    cmd->add_option("--frames", o->frames, "animation: frames 1..N of the bundled sample, N >= 2 (default: all)")
        ->check(CLI::Range(2, 100000));
    cmd->add_option("--images", o->images,
                    "vectorize: cartoon images benched before the generated sizes (none: no image)")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--composition", o->composition, "compose: the composition file (default: the bundled one)")
        ->capture_default_str();
    o->backend.name = "gpu";
    return {cmd, [o] { return run_bench(*o); }};
}

}  // namespace celkit::cli
