// `celkit render [SCENE.json] [-o OUT]`: one frame of a scene painted (LazyBrush) and rendered with
// depth layers, Lumo shading, texture rounding, ambient occlusion and textures (render/frame.hpp);
// --passes writes every intermediate pass for compositing elsewhere.

#include <cctype>
#include <chrono>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/color_space.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/output_group.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/track/chain.hpp"
#include "celkit/track/sequence.hpp"
#include "bundled.hpp"
#include "commands.hpp"
#include "frame_range.hpp"
#include "frame_records.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

namespace fs = std::filesystem;

struct RenderOptions {
    std::string scene, output = "celkit-render.png", passes, cache, frames, record;
    ChainChoice chain;
    int frame = 0;
    bool stats = false, from_cache = false;
    BackendChoice backend;
};

ImageF with_alpha(const ImageF& rgb)
{
    ImageF out(rgb.width(), rgb.height(), 4, 1.0f);
    std::copy(rgb.data().begin(), rgb.data().end(), out.data().begin());
    return out;
}

ImageF label_pass(const ImageI32& labels)
{
    ImageF pass(labels.width(), labels.height(), 1);
    for (std::size_t i = 0; i < pass.data().size(); ++i) pass.data()[i] = static_cast<float>(labels.data()[i]) / 65535.0f;
    return pass;
}

ImageF channels_of(const ImageF& image, int count)
{
    ImageF out(image.width(), image.height(), count);
    std::copy_n(image.data().begin(), out.data().size(), out.data().begin());
    return out;
}

// --passes F.exr: every pass as a layer of one EXR (layer.channel names; labels as exact integer ids).
void write_pass_layers(io::OutputGroup& outputs, const fs::path& file, const render::FramePasses& p)
{
    ImageF labels(p.labels.width(), p.labels.height(), 1);
    for (std::size_t i = 0; i < labels.data().size(); ++i) labels.data()[i] = static_cast<float>(p.labels.data()[i]);
    const ImageF color = with_alpha(p.color);
    io::write_exr_layers(outputs.stage(file, "--passes"),
                         {{"color", &color, {"R", "G", "B", "A"}},
                          {"base", &p.base, {"R", "G", "B", "A"}},
                          {"shading", &p.shading, {"R", "G", "B"}},
                          {"ao", &p.ao, {"Y"}},
                          {"normals", &p.normals, {"X", "Y", "Z"}},
                          {"depth", &p.depth, {"Z"}},
                          {"uv", &p.uv, {"U", "V"}},
                          {"labels", &labels, {"Y"}}});
}

void write_passes(io::OutputGroup& outputs, const fs::path& dir, const render::FramePasses& p)
{
    fs::create_directories(dir);
    const auto at = [&](const char* name) { return outputs.stage(dir / name, std::string("the pass ") + name); };
    io::write_png(at("labels.png"), label_pass(p.labels), 16);
    io::write_exr(at("depth.exr"), p.depth);
    io::write_exr(at("normals.exr"), p.normals);
    io::write_exr(at("uv.exr"), p.uv);
    io::write_exr(at("shading.exr"), p.shading);
    io::write_exr(at("ao.exr"), p.ao);
    io::write_png(at("color.png"), linear_to_srgb(channels_of(p.base, 3)));
}

int run_render(RenderOptions o)
{
    using Clock = std::chrono::steady_clock;
    const bool sample = o.scene.empty();
    if (sample) {
        o.scene = sample_scene().string();
        if (!fs::exists(o.scene))
            throw IoError("no scene given and the bundled sample " + o.scene +
                          " is missing: pass a scene file (see celkit render --help)");
    }
    const bool patterned = check_pattern(o.output) == 1;
    const io::FileFormat out_format = io::format_from_path(o.output);  // refuse before any work
    if (out_format != io::FileFormat::png && out_format != io::FileFormat::exr)
        throw IoError(o.output + ": the frame is written as .png (8-bit RGBA) or .exr");
    const bool pass_layers = !o.passes.empty() && fs::path(o.passes).extension() == ".exr";
    const bool passes_patterned = pass_layers && check_pattern(o.passes) == 1;
    if (!o.passes.empty() && !pass_layers && fs::exists(o.passes) && !fs::is_directory(o.passes))
        throw IoError(o.passes + ": --passes needs a directory, or a file name ending in .exr");
    if (!o.cache.empty() && fs::exists(o.cache) && !fs::is_directory(o.cache))
        throw IoError(o.cache + ": --cache needs a directory");
    // The output's directory is created (like out/ in `-o out/frame_%03d.png`) when the first frame is written.
    const fs::path out_dir = fs::absolute(frame_name(o.output, 1)).parent_path();
    if (fs::exists(out_dir) && !fs::is_directory(out_dir)) throw IoError(o.output + ": " + out_dir.string() + " is not a directory");
    if (!o.frames.empty() && o.frame != 0) throw InvalidArgument("--frame and --frames: give one of them");
    if (o.from_cache && o.cache.empty()) throw InvalidArgument("--from-cache: give the chain's --cache DIR");
    if (o.from_cache && !fs::is_directory(o.cache))
        throw IoError(o.cache + ": no such cache directory (run `celkit chain` with --cache " + o.cache + " first)");

    const Scene scene = load_scene(o.scene);
    const int n = static_cast<int>(scene.frames.size());
    std::pair<int, int> range{1, 1};
    if (!o.frames.empty()) range = parse_range("--frames", o.frames, n);
    else if (o.frame != 0) range = parse_range("--frame", std::to_string(o.frame), n);
    else if (patterned) range = {1, n};
    const auto [first, last] = range;
    const bool sequence = last > first;
    if (sequence && !patterned)
        throw InvalidArgument("-o " + o.output + ": several frames need a pattern like out/frame_%03d.png");
    if (sequence && pass_layers && !passes_patterned)
        throw InvalidArgument("--passes " + o.passes + ": several frames need a pattern like out/passes_%03d.exr");

    const io::LoadedImage frame1 = io::read_image(scene.frames.front());
    const int w = frame1.pixels.width(), h = frame1.pixels.height();
    try {
        check_points_inside(scene, w, h);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(o.scene + ": " + e.what());
    }
    if (scene.labels.size() > 65535) throw InvalidArgument(o.scene + ": more than 65535 labels");
    render::SceneAssets assets;
    try {
        assets = render::load_scene_assets(scene);
    } catch (const IoError& e) {
        throw IoError(o.scene + ": " + e.what());
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(o.scene + ": " + e.what());
    }

    std::unique_ptr<gpu::Context> context;
    const BackendUse use = o.backend.resolve("render", context);
    const ops::Exec& exec = use.exec;
    const bool tty = ProgressLine::enabled();  // a terminal, and no --quiet
    const std::string device = use.decision.summary();
    const auto start = Clock::now();
    int frame_now = 1, rendered = 0;
    auto progress = [&](std::string_view stage) {
        if (!tty) return;
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        const int done = frame_now - 1, total = last;
        char eta[32] = "";
        if (done > 0) std::snprintf(eta, sizeof eta, ", ETA %.0f s", elapsed / done * (total - done));
        std::fprintf(stderr, "\rcelkit render: frame %d/%d %-12.*s%s   ", frame_now, total, static_cast<int>(stage.size()),
                     stage.data(), eta);
        std::fflush(stderr);
    };

    render::FrameRenderer renderer(scene.labels, std::move(assets), exec);
    const render::RenderSettings settings = render::RenderSettings::of(scene);
    track::Chain chain(scene, o.chain.params(), exec);
    if (!o.cache.empty())
        chain.use_cache(o.cache, o.scene, o.chain.cache_options(), last, [&](const std::string& warning) {
            std::fprintf(stderr, "%scelkit render: warning: %s\n", tty ? "\r" : "", warning.c_str());
        });
    if (o.from_cache) {  // the farm's render stage: every state must be there before any work
        std::vector<int> missing;
        for (int k = first; k <= last; ++k)
            if (!chain.in_cache(k)) missing.push_back(k);
        if (!missing.empty())
            throw IoError(o.cache + ": no chain state of this scene and options for frame" + (missing.size() > 1 ? "s " : " ") +
                          frame_list(missing) + " (run `celkit chain " + o.scene + " --frames 1-" + std::to_string(last) +
                          " --cache " + o.cache + "` first)");
    }
    FrameRecords records(o.record);
    double chain_ms = 0.0;
    render::FrameStats stats;
    for (int k = o.from_cache ? first : 1; k <= last; ++k) {
        frame_now = k;
        const auto t0 = Clock::now();
        const io::LoadedImage image = k == 1 ? frame1 : io::read_image(scene.frames[static_cast<std::size_t>(k - 1)]);
        const ImageF grey = io::to_luminance(image.pixels);
        const track::FrameState* computed = nullptr;
        try {
            if (o.from_cache) {
                std::string problem;
                computed = chain.cached(k, grey, &problem);
                if (!computed)
                    throw IoError(o.cache + ": frame " + std::to_string(k) + ": the cached chain state cannot be used" +
                                  (problem.empty() ? std::string(" (it changed since the check)") : " (" + problem + ")"));
            } else {
                computed = &chain.state(k, &grey, progress);
            }
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(o.scene + ": " + e.what());
        }
        const track::FrameState& state = *computed;
        chain.release_before(k);  // forward only: the last state is all the next frame needs
        const bool cached = chain.times(k).cached;
        chain_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (k < first) continue;
        const ImageF lineart = render::lineart_of(image);
        render::FramePasses p;
        try {
            p = renderer.render(k, lineart, state.labels, state.depth, settings, &stats, progress, &state.coords);
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(o.scene + ": frame " + std::to_string(k) + ": " + e.what());
        }
        // Everything of this frame is computed: now write it, the frame and its passes all or nothing.
        io::OutputGroup outputs;
        const std::string out = frame_name(o.output, k);
        fs::create_directories(fs::absolute(out).parent_path());
        const fs::path frame_out = outputs.stage(out, "-o");
        if (pass_layers) {
            const std::string file = frame_name(o.passes, k);
            fs::create_directories(fs::absolute(file).parent_path());
            write_pass_layers(outputs, file, p);
        } else if (!o.passes.empty()) {
            char sub[16];
            std::snprintf(sub, sizeof sub, "%03d", k);
            write_passes(outputs, sequence ? fs::path(o.passes) / sub : fs::path(o.passes), p);
        }
        if (out_format == io::FileFormat::png) io::write_png(frame_out, linear_to_srgb(with_alpha(p.color)));  // EXR: linear
        else io::write_exr(frame_out, with_alpha(p.color), true);
        outputs.commit();
        ++rendered;
        const double frame_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        records.add(k, fs::absolute(out).string(), frame_ms / 1000.0, device);
        if (tty) std::fprintf(stderr, "\r%*s\r", 60, "");
        std::printf("%s: frame %d of %s (%dx%d, %zu labels) rendered on %s in %.0f ms (%s %.0f ms)%s%s%s\n", out.c_str(), k,
                    sample ? "the bundled sample" : o.scene.c_str(), w, h, scene.labels.size(), device.c_str(), frame_ms,
                    cached ? "cached chain" : k == 1 ? "paint" : "registration + transfer + paint", chain_ms,
                    o.passes.empty() ? "" : "; passes in ",
                    pass_layers ? frame_name(o.passes, k).c_str() : o.passes.c_str(),
                    o.passes.empty() || pass_layers ? "" : "/");
        std::fflush(stdout);
        if (o.stats) {
            std::printf("  %-10s %10s %10s  %s\n", "stage", "wall ms", "gpu ms", "");
            for (const render::StageTime& st : stats.stages) {
                std::string note;
                const ops::LaplaceReport* r = st.stage == "normals" ? &stats.normals : st.stage == "rounding" ? &stats.rounding : nullptr;
                if (r && r->free_pixels != 0) {  // -1: solved on the device, which counts no pixels
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "%s, %d iterations, relative residual %.2e (2-norm)",
                                  ops::laplace_method_name(r->method), r->iterations, r->relative_residual);
                    note = buf;
                    if (r->free_pixels > 0) note += ", " + std::to_string(r->free_pixels) + " free pixels";
                }
                char gpu_ms[32] = "-";
                if (st.gpu_ms >= 0.0) std::snprintf(gpu_ms, sizeof gpu_ms, "%.1f", st.gpu_ms);
                std::printf("  %-10s %10.1f %10s  %s\n", st.stage.c_str(), st.wall_ms, gpu_ms, note.c_str());
            }
        }
    }
    if (sequence)
        std::printf("%d frames in %.1f s\n", rendered, std::chrono::duration<double>(Clock::now() - start).count());
    return 0;
}

}  // namespace

Command add_render_command(CLI::App& app)
{
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render a frame: paint, depth, shading, texture rounding, occlusion, textures");
    cmd->add_option("scene", o->scene, "scene file (.json, see the README); default: the bundled sample");
    cmd->add_option("-o,--output", o->output, "the frame: .png (8-bit RGBA) or .exr; a pattern like out/frame_%03d.png for several")
        ->capture_default_str();
    cmd->add_option("--frame", o->frame, "one frame, from 1 (default 1)")->check(CLI::Range(1, 1000000000));
    cmd->add_option("--frames", o->frames, "frames A-B (or K); with a %03d pattern in -o the default is all");
    cmd->add_option("--cache", o->cache, "keep the animation chain (registration, carried scribbles and coordinates) here");
    o->chain.add_option(*cmd);
    cmd->add_option("--passes", o->passes,
                    "also write the passes: DIR gets labels.png, depth.exr, normals.exr, uv.exr, shading.exr, ao.exr, "
                    "color.png; a name ending in .exr (with %03d for several frames) gets them all as the layers of "
                    "one EXR (color, base, shading, ao, normals, depth, uv, labels)");
    cmd->add_flag("--from-cache", o->from_cache,
                  "render only: take every frame's chain state from --cache (written by `celkit chain`), refusing "
                  "when one is missing; for a farm's render tasks");
    cmd->add_option("--record", o->record,
                    "write FILE, a table of the frames rendered (frame, output, node, seconds, device), rewritten "
                    "after each frame; `celkit farm manifest` reads it");
    cmd->add_flag("--stats", o->stats, "print per-stage times and solver reports");
    o->backend.add_option(*cmd);
    cmd->footer(
        "Paints the frame from the scene's scribbles (as `celkit paint`), orders the regions by the scene's\n"
        "depth arrows, solves Lumo normals and texture rounding (Laplace), samples the textures, and\n"
        "multiplies colour, shading (scene light + ambient, or shading.envmap), ambient occlusion and the\n"
        "line art. Transparent labels stay paper. Nothing of a frame is written unless every stage succeeds.\n"
        "Later frames are registered to the previous one as rigidly as possible and get its scribbles, depth\n"
        "arrows and texture coordinates carried along (frame 1 is the one the artist paints); passes of a\n"
        "range go to DIR/NNN/.");
    return {cmd, [o] { return run_render(*o); }};
}

}  // namespace celkit::cli
