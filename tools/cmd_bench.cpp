// `celkit bench filters` (and the entry of `bench laplace` and `bench distance`, bench_laplace.cpp and
// bench_distance.cpp): CPU reference vs GPU per operator and size, medians side by side. GPU time is
// given twice: kernels only (timestamps, the cost inside a frame that keeps data on the GPU) and wall
// clock of the whole call (upload, kernels, readback, submit and wait).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>

#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/ops/log_filter.hpp"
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
    std::vector<std::string> images{CELKIT_SAMPLE_CARTOON};  // vectorize: before the generated sizes
    BackendChoice backend;
};

double wall_ms(const std::function<void()>& f)
{
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A cartoon-like grey test frame: flat regions, dark outlines, mild noise.
ImageF bench_image(int w, int h)
{
    ImageF img(w, h, 1);
    std::uint32_t state = 12345u;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            state = state * 1664525u + 1013904223u;
            const float noise = static_cast<float>(state >> 8) / 16777216.0f * 0.04f;
            const float dx = static_cast<float>(x - w / 2), dy = static_cast<float>(y - h / 2);
            const float r = std::sqrt(dx * dx + dy * dy) / static_cast<float>(std::min(w, h));
            const bool outline = std::abs(r - 0.3f) < 0.004f || (x % 97) < 2;
            img.at(x, y) = (outline ? 0.05f : (r < 0.3f ? 0.7f : 0.95f)) + noise;
        }
    return img;
}

std::pair<int, int> parse_size(const std::string& s)
{
    int w = 0, h = 0;
    char x = 0;
    std::istringstream in(s);
    if (!(in >> w >> x >> h) || x != 'x' || w <= 0 || h <= 0 || w > 16384 || h > 16384)
        throw InvalidArgument("--sizes: '" + s + "' is not WIDTHxHEIGHT (1..16384)");
    return {w, h};
}

int run_bench(const BenchOptions& o)
{
    if (o.what == "animation") return run_bench_animation(o.frames, o.repeat);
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
                // The default is the bundled cartoon of the source tree, which a moved binary may lack.
                if (i == CELKIT_SAMPLE_CARTOON && !std::filesystem::exists(i)) {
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
    const gpu::DeviceCaps& caps = context->caps();
    std::printf("device: %s (%s), timestamps %s; CPU reference single-threaded; medians of %d runs\n\n",
                caps.name.c_str(), gpu::device_type_name(caps.type), caps.timestamps ? "yes" : "no", o.repeat);
    std::printf("%-10s %-9s %6s %11s %15s %13s %13s %12s\n", "size", "operator", "sigma", "CPU ms", "GPU kernels ms",
                "GPU wall ms", "CPU/kernels", "CPU/wall");

    struct Op {
        const char* name;
        float sigma;
        std::function<ImageF(const ImageF&, const ops::Exec&)> run;
    };
    const float s = o.sigma;
    const std::vector<Op> ops_list{
        {"gaussian", s, [s](const ImageF& i, const ops::Exec& e) { return ops::gaussian_blur(i, {s}, e); }},
        {"log", s,
         [s](const ImageF& i, const ops::Exec& e) {
             return ops::log_filter(i, {s, 1}, e);
         }},
        {"log4x", s / 2,
         [s](const ImageF& i, const ops::Exec& e) {
             return ops::log_filter(i, {s / 2, 4}, e);
         }},
    };
    for (const std::string& size : o.sizes) {
        const auto [w, h] = parse_size(size);
        const ImageF img = bench_image(w, h);
        for (const Op& op : ops_list) {
            std::vector<double> cpu, gpu_wall, gpu_kernels;
            op.run(img, gpu_exec);  // warm-up: pipeline compilation, first allocations
            for (int r = 0; r < o.repeat; ++r) {
                cpu.push_back(wall_ms([&] { op.run(img, ops::Exec::cpu()); }));
                std::vector<gpu::PassTime> times;
                const ops::Exec e = ops::Exec::gpu(*context, &times);
                gpu_wall.push_back(wall_ms([&] { op.run(img, e); }));
                double k = 0.0;
                for (const auto& t : times)
                    if (t.name != "upload" && t.name != "download") k += t.gpu_ms;
                gpu_kernels.push_back(k);
            }
            const double c = median(cpu), gw = median(gpu_wall), gk = median(gpu_kernels);
            char kernels[32] = "n/a", ratio[32] = "n/a";
            if (caps.timestamps) {
                std::snprintf(kernels, sizeof kernels, "%.2f", gk);
                std::snprintf(ratio, sizeof ratio, "%.2fx", c / gk);
            }
            std::printf("%-10s %-9s %6.2f %11.2f %15s %13.2f %13s %11.2fx\n", size.c_str(), op.name, op.sigma, c,
                        kernels, gw, ratio, c / gw);
            std::fflush(stdout);
        }
    }
    return 0;
}

}  // namespace

Command add_bench_command(CLI::App& app)
{
    auto o = std::make_shared<BenchOptions>();
    CLI::App* cmd = app.add_subcommand("bench", "Benchmarks: CPU reference vs GPU, medians");
    cmd->add_option("what", o->what, "filters | laplace | distance | paint | render | animation | segment | vectorize")
        ->required()
        ->check(
            CLI::IsMember({"filters", "laplace", "distance", "paint", "render", "animation", "segment", "vectorize"}));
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
    o->backend.name = "gpu";
    return {cmd, [o] { return run_bench(*o); }};
}

}  // namespace celkit::cli
