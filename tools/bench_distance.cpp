// `celkit bench distance`: the distance transforms side by side on procedural line art (ring outlines
// and straight strokes 1-3 px wide, 1-4% feature pixels like a scanned drawing): CPU exact
// (Felzenszwalb-Huttenlocher), CPU chamfer 5-7-11, GPU exact and GPU jump flooding, and OpenCV's
// cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE, one thread) when built with OpenCV. Medians of
// --repeat runs of the whole call (GPU: upload, kernels, readback); the error columns compare each
// unsigned distance image with the CPU exact one; speed-up = CPU exact time / this time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#ifdef CELKIT_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include "celkit/gpu/check.hpp"
#include "celkit/gpu/context.hpp"
#include "celkit/ops/distance.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

// Deterministic line art: rings and strokes of width 1-3 px placed by a fixed LCG.
ImageU8 line_art(int w, int h)
{
    ImageU8 f(w, h, 1);
    std::uint32_t state = 2024u;
    const auto unit = [&state] {
        state = state * 1664525u + 1013904223u;
        return static_cast<float>(state >> 8) / 16777216.0f;
    };
    const float s = static_cast<float>(std::min(w, h));
    // Marks pixels within half_width of the shape, over its bounding box.
    const auto draw = [&](float x0, float y0, float x1, float y1, float pad,
                          const std::function<float(float, float)>& dist) {
        const int xa = std::max(0, static_cast<int>(std::floor(std::min(x0, x1) - pad)));
        const int xb = std::min(w - 1, static_cast<int>(std::ceil(std::max(x0, x1) + pad)));
        const int ya = std::max(0, static_cast<int>(std::floor(std::min(y0, y1) - pad)));
        const int yb = std::min(h - 1, static_cast<int>(std::ceil(std::max(y0, y1) + pad)));
        for (int y = ya; y <= yb; ++y)
            for (int x = xa; x <= xb; ++x)
                if (dist(static_cast<float>(x), static_cast<float>(y)) <= 0.0f) f.at(x, y) = 1;
    };
    for (int k = 0; k < 14; ++k) {
        const float cx = unit() * static_cast<float>(w), cy = unit() * static_cast<float>(h);
        const float r = s * (0.03f + 0.2f * unit()), half = 0.5f * (1.0f + std::floor(3.0f * unit()));
        draw(cx - r, cy - r, cx + r, cy + r, half + 1.0f,
             [=](float x, float y) { return std::abs(std::hypot(x - cx, y - cy) - r) - half; });
    }
    for (int k = 0; k < 24; ++k) {
        const float x0 = unit() * static_cast<float>(w), y0 = unit() * static_cast<float>(h);
        const float x1 = std::clamp(x0 + (unit() - 0.5f) * 0.6f * s, 0.0f, static_cast<float>(w - 1));
        const float y1 = std::clamp(y0 + (unit() - 0.5f) * 0.6f * s, 0.0f, static_cast<float>(h - 1));
        const float half = 0.5f * (1.0f + std::floor(3.0f * unit()));
        draw(x0, y0, x1, y1, half + 1.0f, [=](float x, float y) {
            const float dx = x1 - x0, dy = y1 - y0, len2 = std::max(1e-6f, dx * dx + dy * dy);
            const float t = std::clamp(((x - x0) * dx + (y - y0) * dy) / len2, 0.0f, 1.0f);
            return std::hypot(x - x0 - t * dx, y - y0 - t * dy) - half;
        });
    }
    f.at(w / 2, h / 2) = 1;  // never empty, even at tiny sizes
    return f;
}

struct Errors {
    double percent_off = 0.0;  // pixels off by more than 0.5 px
    double max_error = 0.0;
};

Errors compare(const ImageF& d, const ImageF& exact)
{
    Errors e;
    std::size_t off = 0;
    for (std::size_t i = 0; i < exact.data().size(); ++i) {
        const double err = std::abs(static_cast<double>(d.data()[i]) - exact.data()[i]);
        if (!(err <= 0.5)) ++off;
        e.max_error = std::max(e.max_error, std::isnan(err) ? INFINITY : err);
    }
    e.percent_off = 100.0 * static_cast<double>(off) / static_cast<double>(exact.data().size());
    return e;
}

double elapsed_ms(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_bench_distance(const std::vector<std::pair<int, int>>& sizes, int repeat)
{
    std::unique_ptr<gpu::Context> context;
    std::string device = "none";
    try {
        context = std::make_unique<gpu::Context>();
        device = context->caps().name;
    } catch (const gpu::VulkanUnavailable& e) {
        std::fprintf(stderr, "celkit: note: %s; GPU rows are n/a\n", e.what());
    }
    std::printf("device: %s; CPU single-threaded; medians of %d run(s); error vs CPU exact\n", device.c_str(), repeat);
    for (auto [w, h] : sizes) {
        const ImageU8 features = line_art(w, h);
        std::size_t count = 0;
        for (std::uint8_t v : features.data()) count += v != 0;
        std::printf("\n%dx%d line art: %zu feature pixels (%.1f%%)\n", w, h, count,
                    100.0 * static_cast<double>(count) / static_cast<double>(features.data().size()));
        std::printf("%-22s %10s %12s %12s %10s %12s\n", "method", "wall ms", "GPU ms", "speed-up", "% > 0.5px",
                    "max err px");
        ops::DistanceParams params;
        params.nearest = false;  // distances only: what the error columns compare (and OpenCV computes)
        const ImageF exact = ops::distance_transform_cpu(features, params).distance;
        double exact_ms = 0.0;

        // One row: run `f` repeat times (plus a warm-up for the GPU), or print why it cannot run.
        const auto row = [&](const char* name, bool gpu, const std::function<ImageF(std::vector<gpu::PassTime>*)>& f) {
            if (gpu && !context) {
                std::printf("%-22s %10s\n", name, "n/a (no Vulkan device)");
                return;
            }
            std::vector<double> wall, kernels;
            ImageF last;
            try {
                if (gpu) f(nullptr);  // pipeline creation, first allocations
                for (int r = 0; r < repeat; ++r) {
                    const BenchStage stage(std::string(name), r + 1, repeat);
                    std::vector<gpu::PassTime> times;
                    const auto t0 = std::chrono::steady_clock::now();
                    last = f(&times);
                    wall.push_back(elapsed_ms(t0));
                    double k = 0.0;
                    for (const auto& t : times) k += std::max(0.0, t.gpu_ms);
                    kernels.push_back(k);
                }
            } catch (const Error& e) {
                std::printf("%-22s %10s (%s)\n", name, "n/a", e.what());
                return;
            }
            const double ms = median(wall);
            if (exact_ms == 0.0) exact_ms = ms;
            char gpu_ms[32] = "-";
            if (gpu && context->caps().timestamps) std::snprintf(gpu_ms, sizeof gpu_ms, "%.2f", median(kernels));
            const Errors e = compare(last, exact);
            std::printf("%-22s %10.2f %12s %11.2fx %10.3f %12.3f\n", name, ms, gpu_ms, exact_ms / ms, e.percent_off,
                        e.max_error);
            std::fflush(stdout);
        };
        row("cpu exact (FH)", false, [&](auto*) { return ops::distance_transform_cpu(features, params).distance; });
        ops::DistanceParams chamfer = params;
        chamfer.method = ops::DistanceMethod::chamfer;
        row("cpu chamfer 5-7-11", false,
            [&](auto*) { return ops::distance_transform_cpu(features, chamfer).distance; });
        row("gpu exact", true, [&](std::vector<gpu::PassTime>* times) {
            return ops::distance_transform_gpu(features, params, *context, times).distance;
        });
        ops::DistanceParams jfa = params;
        jfa.method = ops::DistanceMethod::jfa;
        row("gpu jfa+1", true, [&](std::vector<gpu::PassTime>* times) {
            return ops::distance_transform_gpu(features, jfa, *context, times).distance;
        });
#ifdef CELKIT_HAVE_OPENCV
        cv::setNumThreads(1);
        cv::Mat src(h, w, CV_8U);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) src.at<std::uint8_t>(y, x) = features.at(x, y) ? 0 : 255;  // to zeros
        row("opencv DIST_L2 precise", false, [&](auto*) {
            cv::Mat dst;
            cv::distanceTransform(src, dst, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
            ImageF out(w, h, 1);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) out.at(x, y) = dst.at<float>(y, x);
            return out;
        });
#else
        std::printf("%-22s %10s\n", "opencv", "n/a (built without OpenCV)");
#endif
    }
    return 0;
}

}  // namespace celkit::cli
