// `celkit bench filters`: per size, the Gaussian, the LoG and the 4x LoG on a cartoon-like frame, medians
// of --repeat runs of: the CPU path (single-threaded; the sweep table it runs is named), OpenCV doing the
// same arithmetic on one thread when built with it, and the GPU, as kernels only (timestamps: the cost
// inside a frame whose data stays on the device) and as the wall clock of the whole call (upload,
// kernels, readback, submit and wait). Per GPU pass: its time, the bytes it must move (inputs read once,
// outputs written once) and that rate as a share of the copy kernel's (copy_vec4 at W x H x 16 bytes,
// the dense plane of the 4x LoG), and the FMAs it executes as a share of the FMA kernel's rate
// (fma_vec4); both yardsticks are measured in the same run. A pass is bound by the larger share.
#include "bench_filters.hpp"
#include "bench_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <utility>

#ifdef CELKIT_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/ops/log_filter.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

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

// Copy bandwidth of a compute kernel moving one vec4 per invocation, GB/s (read + written bytes).
double copy_kernel_gbs(gpu::Context& context, VkDeviceSize bytes, int repeat)
{
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    gpu::Buffer a(context, bytes, usage, gpu::MemoryUsage::device_local);
    gpu::Buffer b(context, bytes, usage, gpu::MemoryUsage::device_local);
    const auto count = static_cast<std::uint32_t>(bytes / 16), row = 4096u;
    const CopyPush push{static_cast<std::int32_t>(count), static_cast<std::int32_t>(row)};
    std::vector<double> ms;
    for (int r = 0; r < repeat + 1; ++r) {
        gpu::Recorder rec(context);
        rec.fill(a, 0);
        rec.dispatch(copy_vec4,
                     {gpu::Binding::buffer(a, gpu::Access::read), gpu::Binding::buffer(b, gpu::Access::write)}, push,
                     gpu::groups_for(copy_vec4, row, (count + row - 1) / row), "copy_vec4");
        const auto t = rec.submit();
        if (r > 0 && !t.empty() && t.back().gpu_ms > 0.0) ms.push_back(t.back().gpu_ms);  // first run: warm-up
    }
    return ms.empty() ? 0.0 : 2.0 * static_cast<double>(bytes) / (median(ms) * 1e6);
}

// Fused multiply-adds per second of a compute kernel running independent vec4 FMA chains in registers
// (fma_vec4), in lane operations: the device's arithmetic rate as the filter kernels see it.
double fma_kernel_gops(gpu::Context& context, int repeat)
{
    const std::uint32_t count = 65536, row = 4096;
    const FmaPush push{static_cast<std::int32_t>(count), static_cast<std::int32_t>(row), 64, 0.999f};
    gpu::Buffer dst(context, VkDeviceSize(count) * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                    gpu::MemoryUsage::device_local);
    std::vector<double> ms;
    for (int r = 0; r < repeat + 1; ++r) {
        gpu::Recorder rec(context);
        rec.dispatch(fma_vec4, {gpu::Binding::buffer(dst, gpu::Access::write)}, push,
                     gpu::groups_for(fma_vec4, row, count / row), "fma_vec4");
        const auto t = rec.submit();
        if (r > 0 && !t.empty() && t.back().gpu_ms > 0.0) ms.push_back(t.back().gpu_ms);
    }
    const double fmas = double(count) * push.iters * 8 * 4;
    return ms.empty() ? 0.0 : fmas / (median(ms) * 1e6);
}

// What a pass must do for a W x H x C input: bytes (inputs read once, outputs written once, 4 bytes a
// sample) and the lane FMAs its kernel executes (the streaming column passes run their fixed window).
struct PassModel {
    double bytes = 0.0, fmas = 0.0;
};

PassModel pass_model(const std::string& pass, int w, int h, int c, float sigma)
{
    const double px = double(w) * h * c, plane = 4.0 * px;
    const int gr = ops::filter_radius(sigma), lr = ops::log_radius(sigma);
    const int stream_taps = 2 * ops::kStreamColumnRadius + 1;
    if (pass == "gaussian_rows") return {2 * plane, (2 * gr + 1) * px};
    if (pass == "gaussian_cols") return {2 * plane, (gr <= ops::kStreamColumnRadius ? stream_taps : 2 * gr + 1) * px};
    if (pass == "log_rows") return {3 * plane, 2.0 * (2 * lr + 1) * px};
    if (pass == "log_cols") return {3 * plane, 2.0 * (lr <= ops::kStreamColumnRadius ? stream_taps : 2 * lr + 1) * px};
    const int count = ops::polyphase4(ops::log_weights(4.0f * sigma).smooth).count();
    if (pass == "log4x_rows") return {9 * plane, 2.0 * count * 4 * px};  // 1 in, 2 x (4W x H) out
    if (pass == "log4x_cols")                                            // 2 x (4W x H) in, 16 out
        return {24 * plane, 2.0 * (count <= ops::kLog4xStreamTaps ? ops::kLog4xStreamTaps : count) * 16 * px};
    return {};
}

#ifdef CELKIT_HAVE_OPENCV
// OpenCV doing the same arithmetic as celkit's operators: the same kernels, BORDER_REPLICATE (clamp to
// edge), float throughout; resize INTER_LINEAR samples at (X + 0.5)/4 - 0.5 like upsample4x. The
// kernels and the output matrices are made once and reused by every run (OpenCV's best case: only the
// filtering is timed, while celkit's runs allocate their output).
class OpencvFilter {
public:
    OpencvFilter(std::string op, const ImageF& img, float sigma)
        : op_(std::move(op)),
          sigma_(sigma),
          src_(img.height(), img.width(), CV_32F, const_cast<float*>(img.plane(0).data()))
    {
        const float s = op_ == "log4x" ? 4.0f * sigma : sigma;
        const ops::LogWeights lw = ops::log_weights(s);
        smooth_ = cv::Mat(lw.smooth, true);
        second_ = cv::Mat(lw.second, true);
    }
    void run()
    {
        if (op_ == "gaussian") {
            const int k = 2 * ops::filter_radius(sigma_) + 1;
            cv::GaussianBlur(src_, out_, cv::Size(k, k), sigma_, sigma_, cv::BORDER_REPLICATE);
        } else if (op_ == "log") {
            log(src_);
        } else {
            cv::resize(src_, up_, cv::Size(4 * src_.cols, 4 * src_.rows), 0, 0, cv::INTER_LINEAR);
            log(up_);
        }
    }
    ImageF result() const
    {
        ImageF r(out_.cols, out_.rows, 1);
        for (int y = 0; y < out_.rows; ++y)
            std::copy_n(out_.ptr<float>(y), out_.cols, r.plane(0).data() + static_cast<std::size_t>(y) * out_.cols);
        return r;
    }

private:
    void log(const cv::Mat& in)
    {
        cv::sepFilter2D(in, a_, CV_32F, second_, smooth_, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
        cv::sepFilter2D(in, b_, CV_32F, smooth_, second_, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
        cv::add(a_, b_, out_);
    }
    std::string op_;
    float sigma_;
    cv::Mat src_, smooth_, second_, up_, a_, b_, out_;
};

double max_abs_diff(const ImageF& a, const ImageF& b)
{
    double d = 0.0;
    for (std::size_t i = 0; i < a.data().size(); ++i) d = std::max(d, double(std::abs(a.data()[i] - b.data()[i])));
    return d;
}
#endif

}  // namespace

int run_bench_filters(const std::vector<std::pair<int, int>>& sizes, int repeat, float sigma, gpu::Context& context)
{
    const gpu::DeviceCaps& caps = context.caps();
#ifdef CELKIT_HAVE_OPENCV
    cv::setNumThreads(1);
    const std::string opencv = std::string("OpenCV ") + CV_VERSION + " single-threaded";
#else
    const std::string opencv = "OpenCV: n/a (built without it)";
#endif
    std::printf("device: %s (%s), timestamps %s; CPU single-threaded, %s sweeps; %s; medians of %d runs\n",
                caps.name.c_str(), gpu::device_type_name(caps.type), caps.timestamps ? "yes" : "no",
                ops::cpu_filter_isa(), opencv.c_str(), repeat);

    struct Op {
        const char* name;
        float sigma;
        std::function<ImageF(const ImageF&, const ops::Exec&)> run;
    };
    const float s = sigma;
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
    for (const auto& [w, h] : sizes) {
        const ImageF img = bench_image(w, h);
        const double copy_gbs = copy_kernel_gbs(context, VkDeviceSize(w) * h * 16, repeat);
        const double fma_gops = fma_kernel_gops(context, repeat);
        std::printf(
            "\n%dx%d: copy kernel (copy_vec4, %.1f MB each way) %.2f GB/s; FMA kernel (fma_vec4) %.2f G FMA/s\n", w, h,
            w * h * 16 / 1e6, copy_gbs, fma_gops);
        std::printf("%-9s %5s %9s %10s %10s %10s %12s %11s %11s\n", "operator", "sigma", "CPU ms", "OpenCV ms",
                    "CPU/OpenCV", "|CPU-CV|", "GPU kern ms", "GPU wall ms", "CPU/kern");
        std::vector<std::string> pass_lines;
        for (const Op& op : ops_list) {
            const ops::Exec gpu_exec = ops::Exec::gpu(context);
            op.run(img, gpu_exec);  // warm-up: pipeline compilation, first allocations
            std::vector<double> cpu, cv_ms, gpu_wall, gpu_kernels;
            std::map<std::string, std::vector<double>> passes;
            ImageF cpu_out;
#ifdef CELKIT_HAVE_OPENCV
            OpencvFilter opencv_op(op.name, img, op.sigma);
            opencv_op.run();  // warm-up: the output matrices
#endif
            for (int r = 0; r < repeat; ++r) {
                const BenchStage stage(std::string(op.name), r + 1, repeat);
                cpu.push_back(wall_ms([&] { cpu_out = op.run(img, ops::Exec::cpu()); }));
#ifdef CELKIT_HAVE_OPENCV
                cv_ms.push_back(wall_ms([&] { opencv_op.run(); }));
#endif
                std::vector<gpu::PassTime> times;
                const ops::Exec e = ops::Exec::gpu(context, &times);
                gpu_wall.push_back(wall_ms([&] { op.run(img, e); }));
                double k = 0.0;
                std::map<std::string, double> per_pass;
                for (const auto& t : times)
                    if (t.name != "upload" && t.name != "download") {
                        k += t.gpu_ms;
                        per_pass[t.name] += t.gpu_ms;
                    }
                gpu_kernels.push_back(k);
                for (const auto& [name, ms] : per_pass) passes[name].push_back(ms);
            }
            const double c = median(cpu), gw = median(gpu_wall), gk = median(gpu_kernels);
            char cv_col[32] = "n/a", ratio_cv[32] = "n/a", diff[32] = "n/a", kernels[32] = "n/a", ratio[32] = "n/a";
            if (!cv_ms.empty()) {
                std::snprintf(cv_col, sizeof cv_col, "%.2f", median(cv_ms));
                std::snprintf(ratio_cv, sizeof ratio_cv, "%.2fx", c / median(cv_ms));
#ifdef CELKIT_HAVE_OPENCV
                std::snprintf(diff, sizeof diff, "%.1e", max_abs_diff(cpu_out, opencv_op.result()));
#endif
            }
            if (caps.timestamps) {
                std::snprintf(kernels, sizeof kernels, "%.2f", gk);
                std::snprintf(ratio, sizeof ratio, "%.2fx", c / gk);
                for (const auto& [name, ms] : passes) {
                    const double t = median(ms);
                    const PassModel m = pass_model(name, w, h, img.channels(), op.sigma);
                    const double gbs = m.bytes / (t * 1e6), gops = m.fmas / (t * 1e6);
                    const double of_copy = copy_gbs > 0 ? 100 * gbs / copy_gbs : 0.0;
                    const double of_fma = fma_gops > 0 ? 100 * gops / fma_gops : 0.0;
                    char line[200];
                    std::snprintf(
                        line, sizeof line,
                        "  %-9s %-14s %8.2f ms %7.1f MB %6.2f GB/s %4.0f%% of copy %7.2f G FMA/s %4.0f%% of FMA",
                        op.name, name.c_str(), t, m.bytes / 1e6, gbs, of_copy, gops, of_fma);
                    pass_lines.emplace_back(line);
                }
            }
            std::printf("%-9s %5.2f %9.2f %10s %10s %10s %12s %11.2f %11s\n", op.name, op.sigma, c, cv_col, ratio_cv,
                        diff, kernels, gw, ratio);
            std::fflush(stdout);
        }
        std::printf("GPU passes (bytes: inputs read once, outputs written once; FMAs the kernel executes):\n");
        for (const std::string& l : pass_lines) std::printf("%s\n", l.c_str());
#ifdef CELKIT_HAVE_OPENCV
        // The cheaper LoG many pipelines use: Gaussian blur, then a 3x3 Laplacian (not the same operator).
        std::vector<double> cheap;
        const cv::Mat src(h, w, CV_32F, const_cast<float*>(img.plane(0).data()));
        cv::Mat blurred, lap;
        for (int r = 0; r <= repeat; ++r) {  // first run: warm-up
            const double t = wall_ms([&] {
                cv::GaussianBlur(src, blurred, cv::Size(0, 0), s, s, cv::BORDER_REPLICATE);
                cv::Laplacian(blurred, lap, CV_32F, 1, 1.0, 0.0, cv::BORDER_REPLICATE);
            });
            if (r > 0) cheap.push_back(t);
        }
        std::printf("(OpenCV GaussianBlur + 3x3 Laplacian, a cheaper LoG approximation: %.2f ms)\n", median(cheap));
#endif
    }
    return 0;
}

}  // namespace celkit::cli
