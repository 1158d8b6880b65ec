// celkit-viewer --bench (bench.hpp).
#include "bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace celkit::viewer {

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v)
{
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

void bench_step(Bench& b, bool shown_current, int& target, Look& look, int n, const Frame* frame)
{
    const auto now = Clock::now();
    if (b.phase == 2) b.loop_ms.push_back(ms(b.last_draw, now));
    b.last_draw = now;
    if (!shown_current) return;
    if (frame) b.last_stats = frame->stats;
    const int last_scrub = std::min(n, 1 + Bench::kScrub);
    if (b.phase == 0) {
        b.first_ms = ms(b.started, now);
        b.phase = last_scrub > 1 ? 1 : 2;
    } else if (b.phase == 1) {
        b.scrub_ms.push_back(ms(b.t0, now));
        if (frame) b.scrub_chain_ms.push_back(frame->chain_ms), b.scrub_stats = frame->stats;
        if (target >= last_scrub) b.phase = 2;
    } else if (b.phase == 2) {
        if (b.step > 0) b.light_ms.push_back(ms(b.t0, now));
        if (++b.step > Bench::kLightSteps) {
            b.phase = 3;
            return;
        }
    }
    b.t0 = Clock::now();
    if (b.phase == 1) ++target;
    if (b.phase == 2) {
        const float a = 0.157f * static_cast<float>(b.step);  // 9 degrees a step around the view axis
        look.settings.shading.light = {0.6f * std::cos(a), 0.6f * std::sin(a), 0.8f};
    }
}

void bench_report(const Bench& b, const gpu::Context& context, int fw, int fh, VkExtent2D window)
{
    std::printf("celkit-viewer --bench on %s (frame %dx%d, window %ux%u), medians\n", context.caps().name.c_str(), fw, fh,
                window.width, window.height);
    std::printf("  first frame on screen (paint + render, cold, from start-up)   %8.1f ms\n", b.first_ms);
    if (!b.scrub_ms.empty())
        std::printf("  not-yet-cached frame on screen (chain step + render), %d     %8.1f ms  (min %.1f, max %.1f)\n",
                    static_cast<int>(b.scrub_ms.size()), median(b.scrub_ms), *std::min_element(b.scrub_ms.begin(), b.scrub_ms.end()),
                    *std::max_element(b.scrub_ms.begin(), b.scrub_ms.end()));
    if (!b.scrub_chain_ms.empty()) {
        std::printf("    of which the chain step                                   %8.1f ms\n", median(b.scrub_chain_ms));
        for (const render::StageTime& t : b.scrub_stats.stages) {
            char gpu_ms[32] = "-";
            if (t.gpu_ms >= 0.0) std::snprintf(gpu_ms, sizeof gpu_ms, "%.1f ms", t.gpu_ms);
            std::printf("    last scrubbed-to render: %-10s %7.1f ms wall, GPU %s\n", t.stage.c_str(), t.wall_ms, gpu_ms);
        }
    }
    std::vector<double> sorted = b.light_ms;
    std::sort(sorted.begin(), sorted.end());
    std::printf("  light drag: change to frame on screen (re-shade), %d steps  %8.1f ms  (p90 %.1f)\n",
                static_cast<int>(sorted.size()), median(b.light_ms), sorted.empty() ? 0.0 : sorted[sorted.size() * 9 / 10]);
    std::printf("  UI loop while dragging, per drawn frame                      %8.1f ms\n", median(b.loop_ms));
    for (const render::StageTime& t : b.last_stats.stages) {
        char gpu_ms[32] = "-";
        if (t.gpu_ms >= 0.0) std::snprintf(gpu_ms, sizeof gpu_ms, "%.1f ms", t.gpu_ms);
        std::printf("    last re-shade: %-10s %7.1f ms wall, GPU %s\n", t.stage.c_str(), t.wall_ms, gpu_ms);
    }
}

}  // namespace celkit::viewer
