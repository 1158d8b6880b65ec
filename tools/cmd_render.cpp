// `celkit render [SCENE.json] [-o OUT]`: one frame of a scene painted (LazyBrush) and rendered with
// depth layers, Lumo shading, texture rounding, ambient occlusion and textures (render/frame.hpp);
// --passes writes every intermediate pass for compositing elsewhere.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/paint/lazybrush.hpp"
#include "celkit/render/frame.hpp"
#include "commands.hpp"

namespace celkit::cli {

namespace {

namespace fs = std::filesystem;

struct RenderOptions {
    std::string scene, output = "celkit-render.png", passes;
    int frame = 1;
    bool stats = false;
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

int run_render(RenderOptions o)
{
    const bool sample = o.scene.empty();
    if (sample) {
        o.scene = CELKIT_SAMPLE_SCENE;
        if (!fs::exists(o.scene))
            throw IoError(std::string("no scene given and the bundled sample ") + CELKIT_SAMPLE_SCENE +
                          " is missing: pass a scene file (see celkit render --help)");
    }
    const io::FileFormat out_format = io::format_from_path(o.output);  // refuse before any work
    if (out_format != io::FileFormat::png && out_format != io::FileFormat::exr)
        throw IoError(o.output + ": the frame is written as .png (8-bit RGBA) or .exr");
    if (!o.passes.empty() && fs::exists(o.passes) && !fs::is_directory(o.passes))
        throw IoError(o.passes + ": --passes needs a directory");
    const fs::path out_dir = fs::absolute(o.output).parent_path();
    if (!fs::is_directory(out_dir)) throw IoError(o.output + ": directory " + out_dir.string() + " does not exist");

    const Scene scene = load_scene(o.scene);
    if (o.frame < 1 || o.frame > static_cast<int>(scene.frames.size()))
        throw InvalidArgument("--frame " + std::to_string(o.frame) + ": the scene has " + std::to_string(scene.frames.size()) +
                              " frame(s)");
    if (o.frame != 1)
        throw InvalidArgument("--frame " + std::to_string(o.frame) +
                              ": only frame 1 is painted from the scene's scribbles so far (animation is not implemented yet)");
    const io::LoadedImage frame = io::read_image(scene.frames[static_cast<std::size_t>(o.frame - 1)]);
    const int w = frame.pixels.width(), h = frame.pixels.height();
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
    const ops::Exec exec = o.backend.resolve(context);
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    auto progress = [&](std::string_view stage) {
        if (tty) std::fprintf(stderr, "celkit render: %.*s...\n", static_cast<int>(stage.size()), stage.data());
    };
    const auto start = std::chrono::steady_clock::now();
    progress("paint");
    const ImageF grey = io::to_luminance(frame.pixels);
    const ImageI32 labels =
        paint::lazybrush(grey, scene.scribbles, static_cast<int>(scene.labels.size()), paint::LazyBrushParams{}, exec);
    const double paint_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    render::FrameRenderer renderer(scene.labels, std::move(assets), exec);
    render::FrameStats stats;
    const ImageF lineart = frame.pixels.channels() == 2 || frame.pixels.channels() == 4 ? grey : frame.pixels;
    render::FramePasses p;
    try {
        p = renderer.render(o.frame, lineart, labels, scene.depth, render::RenderSettings::of(scene), &stats, progress);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(o.scene + ": " + e.what());
    }
    const double total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    // Everything is computed: now write (each file atomically), the passes first.
    if (!o.passes.empty()) {
        const fs::path dir(o.passes);
        fs::create_directories(dir);
        io::write_png(dir / "labels.png", label_pass(p.labels), 16);
        io::write_exr(dir / "depth.exr", p.depth);
        io::write_exr(dir / "normals.exr", p.normals);
        io::write_exr(dir / "uv.exr", p.uv);
        io::write_exr(dir / "shading.exr", p.shading);
        io::write_exr(dir / "ao.exr", p.ao);
        io::write_png(dir / "color.png", channels_of(p.base, 3));
    }
    if (out_format == io::FileFormat::png)
        io::write_png(o.output, with_alpha(p.color));
    else
        io::write_exr(o.output, with_alpha(p.color));

    const char* device = exec.backend == ops::Backend::gpu ? context->caps().name.c_str() : "cpu";
    std::printf("%s: frame %d of %s (%dx%d, %zu labels) rendered on %s in %.0f ms%s%s%s\n", o.output.c_str(), o.frame,
                sample ? "the bundled sample" : o.scene.c_str(), w, h, scene.labels.size(), device, total_ms,
                o.passes.empty() ? "" : "; passes in ", o.passes.c_str(), o.passes.empty() ? "" : "/");
    if (o.stats) {
        std::printf("%-10s %10s %10s  %s\n", "stage", "wall ms", "gpu ms", "");
        std::printf("%-10s %10.1f %10s  %s\n", "paint", paint_ms, "-", "LazyBrush (prefilter on the backend, cuts on the CPU)");
        for (const render::StageTime& s : stats.stages) {
            std::string note;
            const ops::LaplaceReport* r = s.stage == "normals" ? &stats.normals : s.stage == "rounding" ? &stats.rounding : nullptr;
            if (r && r->free_pixels > 0) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "%s, %d iterations, relative residual %.2e (2-norm), %d free pixels",
                              ops::laplace_method_name(r->method), r->iterations, r->relative_residual, r->free_pixels);
                note = buf;
            }
            char gpu_ms[32] = "-";
            if (s.gpu_ms >= 0.0) std::snprintf(gpu_ms, sizeof gpu_ms, "%.1f", s.gpu_ms);
            std::printf("%-10s %10.1f %10s  %s\n", s.stage.c_str(), s.wall_ms, gpu_ms, note.c_str());
        }
        std::printf("%-10s %10.1f\n", "total", total_ms);
    }
    return 0;
}

}  // namespace

Command add_render_command(CLI::App& app)
{
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render a frame: paint, depth, shading, texture rounding, occlusion, textures");
    cmd->add_option("scene", o->scene, "scene file (.json, see the README); default: the bundled sample");
    cmd->add_option("-o,--output", o->output, "the frame: .png (8-bit RGBA) or .exr")->capture_default_str();
    cmd->add_option("--frame", o->frame, "frame number, from 1")->capture_default_str();
    cmd->add_option("--passes", o->passes,
                    "also write labels.png, depth.exr, normals.exr, uv.exr, shading.exr, ao.exr, color.png here");
    cmd->add_flag("--stats", o->stats, "print per-stage times and solver reports");
    o->backend.add_option(*cmd);
    cmd->footer(
        "Paints the frame from the scene's scribbles (as `celkit paint`), orders the regions by the scene's\n"
        "depth arrows, solves Lumo normals and texture rounding (Laplace), samples the textures, and\n"
        "multiplies colour, shading (scene light + ambient, or shading.envmap), ambient occlusion and the\n"
        "line art. Transparent labels stay paper. Nothing is written unless every stage succeeds.");
    return {cmd, [o] { return run_render(*o); }};
}

}  // namespace celkit::cli
