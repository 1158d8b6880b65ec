// `celkit bench render`: FrameRenderer (render/frame.hpp) on the bundled character sample, at its own
// size and upscaled (line art bilinear; scribble and depth points, scribble widths and the occlusion
// radius scaled alike), CPU reference and GPU side by side. Per size the labels are painted once
// (LazyBrush on the CPU, not timed with the render) and reused; then, with a fresh renderer each run:
// the cold render, a re-render with a new light (normals and rounding reused: composite only) and one
// with a new rounding strength (its solve warm-started). Medians of --repeat runs, per stage. The
// traffic model (bench_model.hpp) prints each GPU phase's dispatches, submits and bytes with its
// modelled time here and on an H100-class card beside the measured one.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "bench_model.hpp"
#include "bundled.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/gpu/context.hpp"
#include "celkit/paint/lazybrush.hpp"
#include "celkit/render/depth.hpp"
#include "celkit/render/frame.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Bilinear resampling with pixel centres aligned (u = (X + 0.5) * src / dst - 0.5), clamped at the edges.
ImageF resize_bilinear(const ImageF& src, int w, int h)
{
    if (src.width() == w && src.height() == h) return src;
    ImageF out(w, h, src.channels());
    const float sx = static_cast<float>(src.width()) / static_cast<float>(w);
    const float sy = static_cast<float>(src.height()) / static_cast<float>(h);
    for (int y = 0; y < h; ++y) {
        const float v =
            std::clamp((static_cast<float>(y) + 0.5f) * sy - 0.5f, 0.0f, static_cast<float>(src.height() - 1));
        const int y0 = static_cast<int>(v), y1 = std::min(y0 + 1, src.height() - 1);
        const float fy = v - static_cast<float>(y0);
        for (int x = 0; x < w; ++x) {
            const float u =
                std::clamp((static_cast<float>(x) + 0.5f) * sx - 0.5f, 0.0f, static_cast<float>(src.width() - 1));
            const int x0 = static_cast<int>(u), x1 = std::min(x0 + 1, src.width() - 1);
            const float fx = u - static_cast<float>(x0);
            for (int c = 0; c < src.channels(); ++c) {
                const float top = src.at(x0, y0, c) + fx * (src.at(x1, y0, c) - src.at(x0, y0, c));
                const float bottom = src.at(x0, y1, c) + fx * (src.at(x1, y1, c) - src.at(x0, y1, c));
                out.at(x, y, c) = top + fy * (bottom - top);
            }
        }
    }
    return out;
}

// The scene's points, widths and occlusion radius for the frame resized to w x h. Points are pixel
// coordinates with the origin at the top-left corner, so they scale like the pixel centres above;
// lengths scale by the geometric mean of the two factors (exact for the sample's own aspect ratio).
Scene scaled_scene(Scene scene, int src_w, int src_h, int w, int h)
{
    const float sx = static_cast<float>(w) / static_cast<float>(src_w);
    const float sy = static_cast<float>(h) / static_cast<float>(src_h);
    const float s = std::sqrt(sx * sy);
    auto scale = [&](ScenePoint& p) {
        p.x = std::min(p.x * sx, std::nextafter(static_cast<float>(w), 0.0f));
        p.y = std::min(p.y * sy, std::nextafter(static_cast<float>(h), 0.0f));
    };
    for (Scribble& sc : scene.scribbles) {
        for (ScenePoint& p : sc.points) scale(p);
        sc.width *= s;
    }
    for (DepthConstraint& d : scene.depth) {
        scale(d.front);
        scale(d.back);
        for (ScenePoint& p : d.equal) scale(p);
    }
    scene.occlusion.radius *= s;
    return scene;
}

// Shrunk far below its own size the drawing loses strokes and regions merge, so a depth constraint
// may no longer hold (front and back in one region): keep, in order, each constraint that is
// consistent with those kept before it, and say which were dropped.
std::vector<DepthConstraint> consistent_depth(const ImageI32& labels, const Scene& scene)
{
    try {
        (void)render::resolve_depth(labels, scene.labels, scene.depth);
        return scene.depth;
    } catch (const InvalidArgument&) {
    }
    std::vector<DepthConstraint> kept;
    std::string dropped;
    for (std::size_t i = 0; i < scene.depth.size(); ++i) {
        kept.push_back(scene.depth[i]);
        try {
            (void)render::resolve_depth(labels, scene.labels, kept);
        } catch (const InvalidArgument&) {
            kept.pop_back();
            dropped += (dropped.empty() ? "depth[" : ", depth[") + std::to_string(i) + "]";
        }
    }
    std::printf("  (%s dropped: they contradict the label pass painted at this size)\n", dropped.c_str());
    return kept;
}

constexpr std::array<const char*, 3> kPhases{"cold", "new light", "new strength"};

// One phase (cold, new light, new strength) of one backend over the runs.
struct PhaseSamples {
    std::map<std::string, std::vector<double>> wall, gpu;  // per stage, and "total"
    render::FrameStats last;
    gpu::TrafficSnapshot traffic;                        // GPU: of the last run
    std::map<std::string, std::vector<double>> pass_ms;  // GPU: per pass name, its summed timestamps per run
};

std::string iterations_text(const ops::LaplaceReport& r, bool reused)
{
    if (reused) return "reused";
    if (r.free_pixels == 0) return "-";
    if (r.method == ops::LaplaceMethod::direct) return "direct";
    return std::to_string(r.iterations) + (r.converged ? "" : "!");
}

// The renderer's three phases, `repeat` times, each run with a fresh renderer.
std::array<PhaseSamples, 3> measure(const Scene& scene, const render::SceneAssets& assets, const ImageF& lineart,
                                    const ImageI32& labels, const ops::Exec& exec, int repeat)
{
    render::RenderSettings settings[3];
    settings[0] = render::RenderSettings::of(scene);
    settings[1] = settings[0];
    settings[1].shading.light[0] = -settings[1].shading.light[0];  // the light mirrored left-right
    settings[2] = settings[1];
    settings[2].rounding.strength = settings[1].rounding.strength + 0.25f;
    std::array<PhaseSamples, 3> phases;
    for (int r = 0; r < repeat; ++r) {
        const BenchStage stage(std::string(exec.backend == ops::Backend::gpu ? "GPU" : "CPU") + " frames", r + 1,
                               repeat);
        std::vector<gpu::PassTime> passes;
        ops::Exec timed = exec;
        timed.pass_times = &passes;
        render::FrameRenderer renderer(scene.labels, assets, timed);
        for (std::size_t p = 0; p < phases.size(); ++p) {
            render::FrameStats st;
            passes.clear();
            const gpu::TrafficSnapshot before =
                exec.context ? exec.context->traffic().snapshot() : gpu::TrafficSnapshot{};
            const auto t0 = Clock::now();
            (void)renderer.render(1, lineart, labels, scene.depth, settings[p], &st);
            const double total = ms_since(t0);
            if (exec.context) phases[p].traffic = exec.context->traffic().snapshot() - before;
            double gpu_total = 0.0;
            bool gpu_any = false;
            for (const render::StageTime& s : st.stages) {
                phases[p].wall[s.stage].push_back(s.wall_ms);
                if (s.gpu_ms >= 0.0) {
                    phases[p].gpu[s.stage].push_back(s.gpu_ms);
                    gpu_total += s.gpu_ms;
                    gpu_any = true;
                }
            }
            phases[p].wall["total"].push_back(total);
            std::map<std::string, double> by_name;
            for (const gpu::PassTime& t : passes)
                if (t.gpu_ms >= 0.0) by_name[t.name] += t.gpu_ms;
            for (const auto& [name, ms] : by_name) phases[p].pass_ms[name].push_back(ms);
            if (gpu_any) phases[p].gpu["total"].push_back(gpu_total);
            phases[p].last = std::move(st);
        }
    }
    return phases;
}

double median_of(const std::map<std::string, std::vector<double>>& m, const std::string& key)
{
    const auto it = m.find(key);
    return it == m.end() || it->second.empty() ? -1.0 : median(it->second);
}

}  // namespace

int run_bench_render(const std::vector<std::pair<int, int>>& sizes, int repeat)
{
    const std::filesystem::path scene_file = sample_scene();
    if (!std::filesystem::exists(scene_file))
        throw IoError("the bundled sample " + scene_file.string() + " is missing");
    const Scene scene = load_scene(scene_file);
    const io::LoadedImage frame = io::read_image(scene.frames.front());
    const render::SceneAssets assets = render::load_scene_assets(scene);
    const int src_w = frame.pixels.width(), src_h = frame.pixels.height();

    std::unique_ptr<gpu::Context> context;
    BackendChoice choice;
    const ops::Exec gpu_exec = choice.resolve(context);
    const bool have_gpu = gpu_exec.backend == ops::Backend::gpu;
    std::printf(
        "bundled sample (%dx%d, %zu labels): CPU reference (direct solves) vs GPU (%s); labels painted once per "
        "size (LazyBrush, CPU, not in the times); medians of %d run(s)\n",
        src_w, src_h, scene.labels.size(), have_gpu ? context->caps().name.c_str() : "none found", repeat);
    std::printf(
        "iter: solver iterations (multigrid cycles; ! = not converged), direct = the CPU's LDLT, reused = the last "
        "frame's solution; GPU ts = sum of the stage's GPU timestamps\n");

    bool warmed_up = false;
    for (auto [w, h] : sizes) {
        Scene sc = scaled_scene(scene, src_w, src_h, w, h);
        const ImageF pixels = resize_bilinear(frame.pixels, w, h);
        const ImageF grey = io::to_luminance(pixels);
        const ImageF lineart = render::lineart_of(resize_bilinear(io::linear_pixels(frame), w, h));
        auto t0 = Clock::now();
        const ImageI32 labels = paint::lazybrush(grey, sc.scribbles, static_cast<int>(sc.labels.size()),
                                                 paint::LazyBrushParams{}, ops::Exec::cpu());
        const double paint_ms = ms_since(t0);
        std::printf("\n%dx%d (scale %.2f, occlusion radius %.1f px; painted in %.0f ms)\n", w, h,
                    std::sqrt(static_cast<double>(w) * h / (static_cast<double>(src_w) * src_h)), sc.occlusion.radius,
                    paint_ms);
        sc.depth = consistent_depth(labels, sc);
        if (have_gpu && !warmed_up) {
            // Pipelines are built on first use and cached by the context: keep that out of the times.
            (void)measure(sc, assets, lineart, labels, gpu_exec, 1);
            warmed_up = true;
        }
        const auto cpu = measure(sc, assets, lineart, labels, ops::Exec::cpu(), repeat);
        std::array<PhaseSamples, 3> gpu;
        if (have_gpu) gpu = measure(sc, assets, lineart, labels, gpu_exec, repeat);

        std::printf("%-13s %-10s %10s %10s %8s %11s %9s %9s\n", "phase", "stage", "CPU ms", "GPU ms", "GPU/CPU",
                    "GPU ts ms", "CPU iter", "GPU iter");
        for (std::size_t p = 0; p < kPhases.size(); ++p) {
            // The stages in the renderer's order (a "gradients" stage only for labels with stops).
            std::vector<std::string> rows;
            for (const PhaseSamples* b : std::array<const PhaseSamples*, 2>{&cpu[p], &gpu[p]})
                for (const render::StageTime& t : b->last.stages)
                    if (std::find(rows.begin(), rows.end(), t.stage) == rows.end()) rows.push_back(t.stage);
            rows.emplace_back("total");
            for (std::size_t r = 0; r < rows.size(); ++r) {
                const std::string& stage = rows[r];
                const double c = median_of(cpu[p].wall, stage);
                const double g = have_gpu ? median_of(gpu[p].wall, stage) : -1.0;
                const double ts = have_gpu ? median_of(gpu[p].gpu, stage) : -1.0;
                char g_text[32] = "-", ratio[32] = "-", ts_text[32] = "-";
                if (g >= 0.0) std::snprintf(g_text, sizeof g_text, "%.1f", g);
                if (g >= 0.0 && c > 0.0) std::snprintf(ratio, sizeof ratio, "%.2fx", g / c);
                if (ts >= 0.0) std::snprintf(ts_text, sizeof ts_text, "%.1f", ts);
                std::string ci, gi;
                if (stage == "normals" || stage == "rounding") {
                    const bool n = stage == "normals";
                    auto text = [&](const render::FrameStats& s) {
                        return iterations_text(n ? s.normals : s.rounding, n ? s.normals_reused : s.rounding_reused);
                    };
                    ci = text(cpu[p].last);
                    gi = have_gpu ? text(gpu[p].last) : "-";
                }
                char line[160];
                std::snprintf(line, sizeof line, "%-13s %-10s %10.1f %10s %8s %11s %9s %9s", r == 0 ? kPhases[p] : "",
                              stage.c_str(), c, g_text, ratio, ts_text, ci.c_str(), gi.c_str());
                std::string text = line;
                text.erase(text.find_last_not_of(' ') + 1);
                std::printf("%s\n", text.c_str());
            }
        }
        if (have_gpu) {
            const MeasuredDevice device =
                measure_device(*context, VkDeviceSize{static_cast<std::uint32_t>(w * h)} * 16, std::max(3, repeat));
            std::printf("traffic model: copy kernel %.1f GB/s, %.1f us per dependent dispatch (this device)\n",
                        device.model.bandwidth_gbs, device.model.dispatch_us);
            print_traffic_header();
            for (std::size_t p = 0; p < kPhases.size(); ++p)
                print_traffic_row(std::string("GPU ") + kPhases[p], gpu[p].traffic, median_of(gpu[p].wall, "total"),
                                  device.model);
        }
        if (have_gpu && context->caps().timestamps) {
            // Where a GPU frame's time goes: the passes taking 1 ms or more (medians over the runs).
            std::printf("GPU time by pass (ms, medians per frame; passes under 1 ms in every phase left out)\n%-24s",
                        "pass");
            for (const char* phase : kPhases) std::printf(" %13s", phase);
            std::printf("\n");
            std::map<std::string, int> names;
            for (const PhaseSamples& s : gpu)
                for (const auto& [name, ms] : s.pass_ms)
                    if (median(ms) >= 1.0) names[name] = 1;
            for (const auto& [name, unused] : names) {
                std::printf("%-24s", name.c_str());
                for (const PhaseSamples& s : gpu) {
                    const auto it = s.pass_ms.find(name);
                    if (it == s.pass_ms.end())
                        std::printf(" %13s", "-");
                    else
                        std::printf(" %13.1f", median(it->second));
                }
                std::printf("\n");
            }
        }
        // Solves that stopped short of the tolerance (marked !), with their residuals.
        for (std::size_t p = 0; p < kPhases.size(); ++p)
            for (int b = 0; b < (have_gpu ? 2 : 1); ++b) {
                const render::FrameStats& s = b == 0 ? cpu[p].last : gpu[p].last;
                for (const ops::LaplaceReport* r : {&s.normals, &s.rounding})
                    if (r->free_pixels != 0 && !r->converged)
                        std::printf("  ! %s %s %s: %d iterations, relative residual %.2e > %.0e\n",
                                    b == 0 ? "CPU" : "GPU", kPhases[p], r == &s.normals ? "normals" : "rounding",
                                    r->iterations, r->relative_residual, render::RenderSettings::of(sc).tolerance);
            }
        std::fflush(stdout);
    }
    std::printf(
        "\ngoals: lavapipe <= 120 ms per 720x576 frame for shading + rounding + AO + compositing with warm start; "
        "a real GPU well under 4 ms\n");
    return 0;
}

}  // namespace celkit::cli
