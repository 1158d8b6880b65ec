// `celkit bench animation`: the animation chain of TexToons (track/chain.hpp) and the render of each
// frame on the bundled sample, CPU reference and GPU side by side. Each run chains the frames as
// `celkit render --frames` does (a track::Chain, then render::FrameRenderer with the carried
// coordinates) and times every frame's chain step and render; the step's stages come from the chain
// itself (track::StepTimes): the registration of the whole drawing, the per-region registrations, the
// carrying of scribbles, depth and pins (with the check of the carried depth constraints on the new
// labels), the LazyBrush repaint and the texture coordinates (push forward + harmonic extrapolation;
// thin-plate from a second chain on the CPU). Medians of --repeat runs.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/track/chain.hpp"
#include "bundled.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The columns of the table, per frame (pair parts for frames >= 2).
enum Column { whole, regions, carry, harmonic, thin_plate, repaint, chain_step, render_frame, kColumns };

struct BackendSamples {
    // [frame - 1][column]: one sample per run.
    std::vector<std::array<std::vector<double>, kColumns>> at;
    std::vector<double> sequence;      // per run: the sum of chain + render over the frames
    std::vector<int> region_count;     // [frame - 1]: per-region registrations of the pair
};

struct Input {
    Scene scene;
    render::SceneAssets assets;
    std::vector<ImageF> grey, lineart;  // per frame
    track::SequenceParams params;
    render::RenderSettings settings;
};

// One run of the chain and the renders on exec's backend.
void run_once(const Input& in, int frames, const ops::Exec& exec, BackendSamples& s)
{
    s.at.resize(static_cast<std::size_t>(frames));
    s.region_count.assign(static_cast<std::size_t>(frames), -1);
    render::FrameRenderer renderer(in.scene.labels, in.assets, exec);
    track::Chain chain(in.scene, in.params, exec);
    double sequence = 0.0;
    for (int k = 1; k <= frames; ++k) {
        const std::size_t f = static_cast<std::size_t>(k - 1);
        const track::FrameState& state = chain.state(k, &in.grey[f]);
        const track::ChainTimes& t = chain.times(k);
        s.at[f][chain_step].push_back(t.total_ms);
        if (k > 1) {
            s.at[f][whole].push_back(t.stages.registration);
            s.at[f][regions].push_back(t.stages.regions);
            s.region_count[f] = t.stages.region_count;
            s.at[f][carry].push_back(t.stages.carry);
            s.at[f][repaint].push_back(t.stages.paint);
            s.at[f][harmonic].push_back(t.stages.coords);
        }
        const auto t0 = Clock::now();
        (void)renderer.render(k, in.lineart[f], state.labels, state.depth, in.settings, nullptr, {}, &state.coords);
        const double render_ms = ms_since(t0);
        s.at[f][render_frame].push_back(render_ms);
        sequence += t.total_ms + render_ms;
    }
    s.sequence.push_back(sequence);
}

// The thin-plate extrapolation's time per frame: the same chain with it, on the CPU.
void run_thin_plate(const Input& in, int frames, BackendSamples& s)
{
    track::SequenceParams params = in.params;
    params.extrapolation = track::Extrapolation::thin_plate;
    track::Chain chain(in.scene, params, ops::Exec::cpu());
    for (int k = 2; k <= frames; ++k) {
        (void)chain.state(k, &in.grey[static_cast<std::size_t>(k - 1)]);
        s.at[static_cast<std::size_t>(k - 1)][thin_plate].push_back(chain.times(k).stages.coords);
    }
}

double median_or(const std::vector<double>& v, double none = -1.0)
{
    return v.empty() ? none : median(v);
}

std::string ms_text(double v)
{
    if (v < 0.0) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, v < 10.0 ? "%.1f" : "%.0f", v);
    return buf;
}

std::string ratio_text(double gpu, double cpu)
{
    if (gpu < 0.0 || cpu <= 0.0) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2fx", gpu / cpu);
    return buf;
}

}  // namespace

int run_bench_animation(int frames, int repeat)
{
    const std::filesystem::path scene_file = sample_scene();
    if (!std::filesystem::exists(scene_file))
        throw IoError("the bundled sample " + scene_file.string() + " is missing");
    Input in;
    in.scene = load_scene(scene_file);
    const int available = static_cast<int>(in.scene.frames.size());
    if (frames == 0) frames = available;
    if (available < 2)
        throw InvalidArgument(scene_file.string() + ": one frame, no frame pair to register");
    if (frames < 2 || frames > available)
        throw InvalidArgument("--frames " + std::to_string(frames) + ": the bundled sample has frames 1-" +
                              std::to_string(available) + " (at least 2 for a frame pair)");
    in.assets = render::load_scene_assets(in.scene);
    in.settings = render::RenderSettings::of(in.scene);
    for (int k = 0; k < frames; ++k) {
        const io::LoadedImage image = io::read_image(in.scene.frames[static_cast<std::size_t>(k)]);
        in.grey.push_back(io::to_luminance(image.pixels));
        in.lineart.push_back(render::lineart_of(image));
    }
    const int w = in.grey.front().width(), h = in.grey.front().height();

    std::unique_ptr<gpu::Context> context;
    BackendChoice choice;
    const ops::Exec gpu_exec = choice.resolve(context);
    const bool have_gpu = gpu_exec.backend == ops::Backend::gpu;
    std::printf(
        "bundled sample (%dx%d, %zu labels, frames 1-%d of %d): CPU reference vs GPU (%s); medians of %d run(s)\n", w,
        h, in.scene.labels.size(), frames, available, have_gpu ? context->caps().name.c_str() : "none found", repeat);
    std::printf(
        "chain = a track::Chain step (frame 1: paint); render = FrameRenderer with the carried "
        "coordinates; the step's stages (track::StepTimes): whole/regions = ARAP "
        "registration of the drawing / of each textured region (n), carry = scribbles, depth and pins moved and the "
        "carried depth constraints re-checked on the new labels, paint = LazyBrush repaint, harm/tps = coordinates "
        "pushed forward + harmonic / thin-plate extrapolation (thin-plate: a second chain, CPU)\n");

    if (have_gpu) {
        // Pipelines are built on first use and cached by the context: keep that out of the times.
        BackendSamples warm;
        run_once(in, std::min(frames, 2), gpu_exec, warm);
    }
    BackendSamples cpu, gpu;
    for (int r = 0; r < repeat; ++r) {
        const BenchStage stage("animation, frames 1-" + std::to_string(frames), r + 1, repeat);
        run_once(in, frames, ops::Exec::cpu(), cpu);
        run_thin_plate(in, frames, cpu);
        if (have_gpu) run_once(in, frames, gpu_exec, gpu);
    }

    std::printf("\n%-5s | %26s | %24s | %5s %11s %11s %6s | %11s %11s\n", "", "whole registration ms",
                "per-region registrations", "", "paint ms", "harm ms", "tps", "chain ms", "render ms");
    std::printf("%-5s | %8s %8s %8s | %3s %6s %6s %6s | %5s %5s %5s %5s %5s %6s | %5s %5s %5s %5s\n", "frame", "CPU",
                "GPU", "GPU/CPU", "n", "CPU", "GPU", "G/C", "carry", "CPU", "GPU", "CPU", "GPU", "CPU", "CPU", "GPU",
                "CPU", "GPU");
    auto med = [&](const BackendSamples& b, std::size_t f, Column c) {
        return f < b.at.size() ? median_or(b.at[f][c]) : -1.0;
    };
    std::vector<double> pair_reg_cpu, pair_reg_gpu, chain_cpu, chain_gpu, render_cpu, render_gpu;
    for (int k = 1; k <= frames; ++k) {
        const std::size_t f = static_cast<std::size_t>(k - 1);
        const double wc = med(cpu, f, whole), wg = med(gpu, f, whole);
        const double rc = med(cpu, f, regions), rg = med(gpu, f, regions);
        const int n = cpu.region_count[f];
        std::printf("%-5d | %8s %8s %8s | %3s %6s %6s %6s | %5s %5s %5s %5s %5s %6s | %5s %5s %5s %5s\n", k,
                    ms_text(wc).c_str(), ms_text(wg).c_str(), ratio_text(wg, wc).c_str(),
                    n < 0 ? "-" : std::to_string(n).c_str(), ms_text(rc).c_str(), ms_text(rg).c_str(),
                    ratio_text(rg, rc).c_str(), ms_text(med(cpu, f, carry)).c_str(),
                    ms_text(med(cpu, f, repaint)).c_str(), ms_text(med(gpu, f, repaint)).c_str(),
                    ms_text(med(cpu, f, harmonic)).c_str(), ms_text(med(gpu, f, harmonic)).c_str(),
                    ms_text(med(cpu, f, thin_plate)).c_str(), ms_text(med(cpu, f, chain_step)).c_str(),
                    ms_text(med(gpu, f, chain_step)).c_str(), ms_text(med(cpu, f, render_frame)).c_str(),
                    ms_text(med(gpu, f, render_frame)).c_str());
        if (k > 1) {
            pair_reg_cpu.push_back(wc + rc);
            if (wg >= 0.0) pair_reg_gpu.push_back(wg + rg);
            chain_cpu.push_back(med(cpu, f, chain_step));
            if (have_gpu) chain_gpu.push_back(med(gpu, f, chain_step));
        }
        render_cpu.push_back(med(cpu, f, render_frame));
        if (have_gpu) render_gpu.push_back(med(gpu, f, render_frame));
    }
    auto both = [&](const std::vector<double>& c, const std::vector<double>& g) {
        return "CPU " + ms_text(median_or(c)) + ", GPU " + ms_text(median_or(g));
    };
    std::printf("median per pair: registration (whole + regions) %s ms; chain (frames 2-%d) %s ms; render %s ms\n",
                both(pair_reg_cpu, pair_reg_gpu).c_str(), frames, both(chain_cpu, chain_gpu).c_str(),
                both(render_cpu, render_gpu).c_str());
    std::printf("sequence of %d frames (chain + render): %s ms\n", frames, both(cpu.sequence, gpu.sequence).c_str());
    std::printf(
        "goals: <= 200 ms per frame pair for registration on lavapipe; <= 500 ms per frame for the whole chain\n");
    return 0;
}

}  // namespace celkit::cli
