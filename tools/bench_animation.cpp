// `celkit bench animation`: the animation chain of TexToons (track/sequence.hpp) and the render of each
// frame on the bundled sample, CPU reference and GPU side by side. Each run chains the frames as
// `celkit render --frames` does (track::first_frame / next_frame, then render::FrameRenderer with the
// carried coordinates) and times every frame's chain and render; besides, per frame pair, the parts
// of next_frame on the same inputs, outside those times: the registration of the whole drawing, the
// per-region registrations, the carrying of scribbles, depth and pins along next_frame's own
// deformation (with the check of the carried depth constraints on the new labels), the LazyBrush
// repaint, and the texture coordinates (push forward + harmonic or thin-plate extrapolation). The
// parts are composed here as next_frame composes them and checked against its output (a note says
// when they drift apart). Medians of --repeat runs.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/render/depth.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/track/registration.hpp"
#include "celkit/track/sequence.hpp"
#include "celkit/track/transfer.hpp"
#include "commands.hpp"

namespace celkit::cli {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

using RegisterFn =
    std::function<track::Registration(const ImageF&, const ImageU8&, const ImageF&,
                                      const std::vector<track::RegistrationPin>&, const track::RegistrationParams&)>;

// The columns of the table, per frame (pair parts for frames >= 2).
enum Column { whole, regions, carry, harmonic, thin_plate, repaint, chain, render_frame, kColumns };

struct BackendSamples {
    // [frame - 1][column]: one sample per run.
    std::vector<std::array<std::vector<double>, kColumns>> at;
    std::vector<double> sequence;      // per run: the sum of chain + render over the frames
    std::vector<int> region_count;     // [frame - 1]: per-region registrations of the pair
    std::vector<std::string> drifted;  // notes: parts that disagree with next_frame's output
};

struct Input {
    Scene scene;
    render::SceneAssets assets;
    std::vector<ImageF> grey, lineart;  // per frame
    track::SequenceParams params;
    render::RenderSettings settings;
};

bool same_floats(std::span<const float> a, std::span<const float> b)
{
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
    return true;
}

// next_frame's registration half (sequence.cpp): the whole drawing (track::drawing_mask: the shaded
// pixels and their outline ink), then every textured region with enough line pixels on its own,
// composed into W; the paper's identity is filled in by carry below.
struct RegistrationTimes {
    double whole_ms = 0.0, regions_ms = 0.0;
    int regions = 0;
    ImageF deformation;
};

RegistrationTimes time_registration(const Input& in, const track::FrameState& prev, const ImageF& grey,
                                    const RegisterFn& reg)
{
    const Scene& scene = in.scene;
    const track::SequenceParams& params = in.params;
    const int w = prev.grey.width(), h = prev.grey.height(), next = prev.frame + 1;
    auto shaded = [&](int label) {
        return scene.labels[static_cast<std::size_t>(label)].kind != LabelKind::transparent;
    };
    std::vector<track::RegistrationPin> pins;
    for (std::size_t i = 0; i < scene.pins.size(); ++i)
        if (scene.pins[i].frame == next && !std::isnan(prev.pin_points[i].x))
            pins.push_back({prev.pin_points[i], scene.pins[i].to});

    RegistrationTimes t;
    auto t0 = Clock::now();
    const ImageU8 mask = track::drawing_mask(prev.labels, prev.grey, scene.labels, params.registration.line_threshold);
    bool any = false;
    for (std::size_t i = 0; i < mask.data().size() && !any; ++i) any = shaded(prev.labels.data()[i]);
    t.deformation = ImageF(w, h, 2, std::numeric_limits<float>::quiet_NaN());
    if (any) t.deformation = reg(prev.grey, mask, grey, pins, params.registration).deformation;
    t.whole_ms = ms_since(t0);
    t0 = Clock::now();
    if (params.per_region && any) {
        const render::DepthLayers layers = render::resolve_depth(prev.labels, scene.labels, {});
        const std::size_t plane = mask.plane_size();
        for (std::size_t r = 0; r < layers.label.size(); ++r) {
            if (scene.labels[static_cast<std::size_t>(layers.label[r])].kind != LabelKind::texture) continue;
            ImageU8 region(w, h, 1, 0);
            int line_pixels = 0;
            for (std::size_t i = 0; i < plane; ++i)
                if (layers.region.data()[i] == static_cast<int>(r)) {
                    region.data()[i] = 1;
                    line_pixels += prev.grey.data()[i] < params.registration.line_threshold;
                }
            if (line_pixels < params.min_region_line_pixels) continue;
            ++t.regions;
            const ImageF wr = reg(prev.grey, region, grey, pins, params.registration).deformation;
            for (std::size_t i = 0; i < plane; ++i)
                if (region.data()[i] && !std::isnan(wr.data()[i]))
                    for (std::size_t c = 0; c < 2; ++c) t.deformation.data()[i + c * plane] = wr.data()[i + c * plane];
        }
    }
    t.regions_ms = ms_since(t0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (!shaded(prev.labels.at(x, y)) && std::isnan(t.deformation.at(x, y, 0))) {
                t.deformation.at(x, y, 0) = static_cast<float>(x) + 0.5f;
                t.deformation.at(x, y, 1) = static_cast<float>(y) + 0.5f;
            }
    return t;
}

// next_frame's second half along its own deformation W: carry, repaint, coordinates (both ways).
void time_transfer(const Input& in, const track::FrameState& prev, const ImageF& grey, const ImageF& W,
                   const ops::Exec& exec, const track::FrameState& chained, std::array<double, kColumns>& out,
                   std::vector<std::string>& drifted)
{
    const Scene& scene = in.scene;
    const int w = grey.width(), h = grey.height(), next = prev.frame + 1;
    auto t0 = Clock::now();
    std::vector<Scribble> scribbles = track::transfer_scribbles(prev.scribbles, W, w, h);
    for (const Scribble& s : track::scribbles_of_frame(scene, next)) scribbles.push_back(s);
    const std::vector<DepthConstraint> carried_depth = track::transfer_depth(prev.depth, W, w, h);
    std::vector<ScenePoint> pin_points;
    for (const ScenePoint& p : prev.pin_points) {
        const std::optional<ScenePoint> q = std::isnan(p.x) ? std::nullopt : track::move_point(W, p);
        pin_points.push_back(q ? *q : ScenePoint{std::nanf(""), std::nanf("")});
    }
    out[carry] = ms_since(t0);

    t0 = Clock::now();
    const ImageI32 labels =
        paint::lazybrush(grey, scribbles, static_cast<int>(scene.labels.size()), in.params.lazybrush, exec);
    out[repaint] = ms_since(t0);
    // Carried constraints inconsistent with the new labels are dropped (each checked against those kept).
    t0 = Clock::now();
    std::vector<DepthConstraint> depth;
    for (const DepthConstraint& c : carried_depth) {
        depth.push_back(c);
        try {
            (void)render::resolve_depth(labels, scene.labels, depth);
        } catch (const InvalidArgument&) {
            depth.pop_back();
        }
    }
    out[carry] += ms_since(t0);

    ImageF coords[2];
    for (int m = 0; m < 2; ++m) {
        const track::Extrapolation method = m == 0 ? track::Extrapolation::harmonic : track::Extrapolation::thin_plate;
        t0 = Clock::now();
        const track::CoordTransfer pushed = track::push_coords(prev.coords, prev.labels, W, labels, scene.labels);
        coords[m] = track::complete_coords(pushed, labels, scene.labels, method, exec);
        out[m == 0 ? harmonic : thin_plate] = ms_since(t0);
    }

    std::string what;
    if (scribbles.size() != chained.scribbles.size() || depth.size() != chained.depth.size()) what += " carry";
    if (!std::equal(labels.data().begin(), labels.data().end(), chained.labels.data().begin(),
                    chained.labels.data().end()))
        what += " labels";
    if (!same_floats(coords[in.params.extrapolation == track::Extrapolation::harmonic ? 0 : 1].data(),
                     chained.coords.data()))
        what += " coords";
    if (!what.empty()) drifted.push_back("frame " + std::to_string(next) + ":" + what + " differ from next_frame's");
}

// One run of the chain and the renders on exec's backend; the pair parts besides (registration with
// `reg` when given).
void run_once(const Input& in, int frames, const ops::Exec& exec, const RegisterFn* reg, BackendSamples& s)
{
    const bool first_run = s.sequence.empty();
    s.at.resize(static_cast<std::size_t>(frames));
    s.region_count.assign(static_cast<std::size_t>(frames), -1);
    render::FrameRenderer renderer(in.scene.labels, in.assets, exec);
    track::FrameState state;
    double sequence = 0.0;
    for (int k = 1; k <= frames; ++k) {
        const std::size_t f = static_cast<std::size_t>(k - 1);
        auto t0 = Clock::now();
        ImageF W;
        track::FrameState next = k == 1 ? track::first_frame(in.scene, in.grey[f], in.params, exec)
                                        : track::next_frame(in.scene, state, in.grey[f], in.params, exec, &W);
        const double chain_ms = ms_since(t0);
        s.at[f][chain].push_back(chain_ms);
        if (k > 1) {
            std::array<double, kColumns> parts{};
            if (reg) {
                const RegistrationTimes rt = time_registration(in, state, in.grey[f], *reg);
                s.at[f][whole].push_back(rt.whole_ms);
                s.at[f][regions].push_back(rt.regions_ms);
                s.region_count[f] = rt.regions;
                // With the CPU registration this must be next_frame's deformation exactly.
                if (exec.backend == ops::Backend::cpu && first_run && !same_floats(rt.deformation.data(), W.data()))
                    s.drifted.push_back("frame " + std::to_string(k) + ": registration differs from next_frame's");
            }
            std::vector<std::string> drifted;
            time_transfer(in, state, in.grey[f], W, exec, next, parts, drifted);
            if (first_run) s.drifted.insert(s.drifted.end(), drifted.begin(), drifted.end());
            for (Column c : {carry, repaint, harmonic, thin_plate}) s.at[f][c].push_back(parts[c]);
        }
        state = std::move(next);
        t0 = Clock::now();
        (void)renderer.render(k, in.lineart[f], state.labels, state.depth, in.settings, nullptr, {}, &state.coords);
        const double render_ms = ms_since(t0);
        s.at[f][render_frame].push_back(render_ms);
        sequence += chain_ms + render_ms;
    }
    s.sequence.push_back(sequence);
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
    const std::filesystem::path scene_file = CELKIT_SAMPLE_SCENE;
    if (!std::filesystem::exists(scene_file))
        throw IoError(std::string("the bundled sample ") + CELKIT_SAMPLE_SCENE + " is missing");
    Input in;
    in.scene = load_scene(scene_file);
    const int available = static_cast<int>(in.scene.frames.size());
    if (frames == 0) frames = available;
    if (available < 2)
        throw InvalidArgument(std::string(CELKIT_SAMPLE_SCENE) + ": one frame, no frame pair to register");
    if (frames < 2 || frames > available)
        throw InvalidArgument("--frames " + std::to_string(frames) + ": the bundled sample has frames 1-" +
                              std::to_string(available) + " (at least 2 for a frame pair)");
    in.assets = render::load_scene_assets(in.scene);
    in.settings = render::RenderSettings::of(in.scene);
    for (int k = 0; k < frames; ++k) {
        const io::LoadedImage image = io::read_image(in.scene.frames[static_cast<std::size_t>(k)]);
        in.grey.push_back(io::to_luminance(image.pixels));
        in.lineart.push_back(image.pixels.channels() == 2 || image.pixels.channels() == 4 ? in.grey.back()
                                                                                          : image.pixels);
    }
    const int w = in.grey.front().width(), h = in.grey.front().height();

    std::unique_ptr<gpu::Context> context;
    BackendChoice choice;
    const ops::Exec gpu_exec = choice.resolve(context);
    const bool have_gpu = gpu_exec.backend == ops::Backend::gpu;
    const RegisterFn cpu_reg = track::register_frames_cpu;
    std::optional<RegisterFn> gpu_reg;
    if (have_gpu)
        gpu_reg = [gpu_exec](const ImageF& s, const ImageU8& m, const ImageF& t,
                             const std::vector<track::RegistrationPin>& pins, const track::RegistrationParams& p) {
            return track::register_frames(s, m, t, pins, p, gpu_exec);
        };

    std::printf(
        "bundled sample (%dx%d, %zu labels, frames 1-%d of %d): CPU reference vs GPU (%s); medians of %d run(s)\n", w,
        h, in.scene.labels.size(), frames, available, have_gpu ? context->caps().name.c_str() : "none found", repeat);
    std::printf(
        "chain = track::first_frame (frame 1: paint) / next_frame; render = FrameRenderer with the carried "
        "coordinates; the pair parts (next_frame's steps, timed apart on the same inputs): whole/regions = ARAP "
        "registration of the drawing / of each textured region (n), carry = scribbles, depth and pins moved and the "
        "carried depth constraints re-checked on the new labels, paint = LazyBrush repaint, harm/tps = coordinates "
        "pushed forward + harmonic / thin-plate extrapolation (thin-plate: CPU)\n");

    if (have_gpu) {
        // Pipelines are built on first use and cached by the context: keep that out of the times.
        BackendSamples warm;
        run_once(in, std::min(frames, 2), gpu_exec, gpu_reg ? &*gpu_reg : nullptr, warm);
    }
    BackendSamples cpu, gpu;
    for (int r = 0; r < repeat; ++r) {
        run_once(in, frames, ops::Exec::cpu(), &cpu_reg, cpu);
        if (have_gpu) run_once(in, frames, gpu_exec, gpu_reg ? &*gpu_reg : nullptr, gpu);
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
                    ms_text(med(cpu, f, thin_plate)).c_str(), ms_text(med(cpu, f, chain)).c_str(),
                    ms_text(med(gpu, f, chain)).c_str(), ms_text(med(cpu, f, render_frame)).c_str(),
                    ms_text(med(gpu, f, render_frame)).c_str());
        if (k > 1) {
            pair_reg_cpu.push_back(wc + rc);
            if (wg >= 0.0) pair_reg_gpu.push_back(wg + rg);
            chain_cpu.push_back(med(cpu, f, chain));
            if (have_gpu) chain_gpu.push_back(med(gpu, f, chain));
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
    for (const auto* b : {&cpu, &gpu})
        for (const std::string& d : b->drifted)
            std::printf("  note (%s): %s: bench_animation.cpp no longer mirrors track/sequence.cpp\n",
                        b == &cpu ? "CPU" : "GPU", d.c_str());
    std::printf(
        "goals: <= 200 ms per frame pair for registration on lavapipe; <= 500 ms per frame for the whole chain\n");
    return 0;
}

}  // namespace celkit::cli
