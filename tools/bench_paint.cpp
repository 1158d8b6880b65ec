// `celkit bench paint`: LazyBrush on a procedural line drawing (rings, crossing strokes, small gaps)
// with 20 scribbles: the full painting, the prefilter alone, and a repaint after one scribble edit
// (the viewer's case: a scribble moved inside its region, and one added on the paper), medians, with
// the number of max-flow runs, against the goals of <= 1 s at 720x576 and <= 200 ms per repaint.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "celkit/ops/log_filter.hpp"
#include "celkit/paint/lazybrush.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_bench_paint(const std::vector<std::pair<int, int>>& sizes, int repeat)
{
    std::unique_ptr<gpu::Context> context;
    BackendChoice choice;
    const ops::Exec exec = choice.resolve(context);
    std::printf("prefilter on %s, cuts on the CPU (1 thread); medians of %d run(s)\n",
                exec.backend == ops::Backend::gpu ? context->caps().name.c_str() : "cpu", repeat);
    std::printf("%-10s %7s %9s %12s %5s %12s %11s %5s %11s %5s\n", "size", "labels", "scribbles", "paint ms", "cuts",
                "prefilter ms", "move ms", "cuts", "add ms", "cuts");
    for (auto [w, h] : sizes) {
        // 4 x 5 rings with 2-px strokes (some with a 2-px gap) and a scribble in each; background outside.
        ImageF art(w, h, 1, 1.0f);
        std::vector<Scribble> scribbles;
        const float cw = static_cast<float>(w) / 5.0f, chh = static_cast<float>(h) / 4.0f;
        const float r = 0.4f * std::min(cw, chh);
        int label = 1;
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 5; ++i, ++label) {
                const float cx = cw * (static_cast<float>(i) + 0.5f), cy = chh * (static_cast<float>(j) + 0.5f);
                for (int y = static_cast<int>(cy - r - 2); y <= static_cast<int>(cy + r + 2); ++y)
                    for (int x = static_cast<int>(cx - r - 2); x <= static_cast<int>(cx + r + 2); ++x) {
                        if (x < 0 || y < 0 || x >= w || y >= h) continue;
                        const float d = std::abs(std::hypot(static_cast<float>(x) + 0.5f - cx, static_cast<float>(y) + 0.5f - cy) - r);
                        const bool gap = (label % 3 == 0) && std::abs(static_cast<float>(y) + 0.5f - cy) < 1.0f && static_cast<float>(x) > cx;
                        if (d < 1.0f && !gap) art.at(x, y) = 0.1f;
                    }
                scribbles.push_back({label % 8 + 1, {{cx - 0.3f * r, cy}, {cx + 0.3f * r, cy}}, 3.0f, false});
            }
        scribbles.push_back({0, {{2.0f, 2.0f}, {static_cast<float>(w) - 3.0f, 2.0f}}, 3.0f, false});
        const int label_count = 9;
        std::vector<double> paint_ms, filter_ms, move_ms, add_ms;
        int cuts = 0, move_cuts = 0, add_cuts = 0;
        for (int rep = 0; rep < repeat; ++rep) {
            const BenchStage stage(std::to_string(w) + "x" + std::to_string(h), rep + 1, repeat);
            auto t0 = std::chrono::steady_clock::now();
            (void)ops::log_filter(art, {1.0f, 1}, exec);
            filter_ms.push_back(ms_since(t0));
            t0 = std::chrono::steady_clock::now();
            paint::LazyBrush brush(art, label_count, {}, exec);
            (void)brush.paint(scribbles);
            paint_ms.push_back(ms_since(t0));
            cuts = brush.last_cuts();
            // The artist moves one scribble inside its ring, then adds one on the paper between rings
            // (the largest region: its recut spans the whole background).
            std::vector<Scribble> edited = scribbles;
            edited[3].points[0].x += 2.0f;
            t0 = std::chrono::steady_clock::now();
            (void)brush.repaint(edited);
            move_ms.push_back(ms_since(t0));
            move_cuts = brush.last_cuts();
            edited.push_back({5, {{cw, chh}, {cw + 4.0f, chh + 4.0f}}, 3.0f, false});
            t0 = std::chrono::steady_clock::now();
            (void)brush.repaint(edited);
            add_ms.push_back(ms_since(t0));
            add_cuts = brush.last_cuts();
        }
        char size[32];
        std::snprintf(size, sizeof size, "%dx%d", w, h);
        std::printf("%-10s %7d %9zu %12.1f %5d %12.1f %11.1f %5d %11.1f %5d\n", size, label_count, scribbles.size(),
                    median(paint_ms), cuts, median(filter_ms), median(move_ms), move_cuts, median(add_ms), add_cuts);
        std::fflush(stdout);
    }
    std::printf("goals: <= 1000 ms for the full 720x576 painting (prefilter included), <= 200 ms to repaint after one edit\n");
    return 0;
}

}  // namespace celkit::cli
