// `celkit paint SCENE.json -o OUT`: LazyBrush painting of a scene's frame 1 from its scribbles
// (paint/lazybrush.hpp), written flat (paint/flat.hpp); --labels writes the label pass.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/core/output_group.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/paint/flat.hpp"
#include "celkit/paint/lazybrush.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/track/sequence.hpp"
#include "commands.hpp"

namespace celkit::cli {

namespace {

struct PaintOptions {
    std::string scene, output, labels;
    BackendChoice backend;
};

int run_paint(const PaintOptions& o)
{
    const io::FileFormat out_format = io::format_from_path(o.output);  // refuse before any work
    if (out_format == io::FileFormat::jpeg) throw IoError(o.output + ": JPEG output is not supported (use .png, .exr or .pfm)");
    if (!o.labels.empty() && io::format_from_path(o.labels) != io::FileFormat::png)
        throw IoError(o.labels + ": the label pass is a 16-bit PNG (use .png)");
    io::OutputGroup outputs;  // all or nothing, checked before any work
    const std::filesystem::path output = outputs.stage(o.output, "-o");
    const std::filesystem::path labels_out = outputs.stage_optional(o.labels, "--labels");
    const Scene scene = load_scene(o.scene);
    const io::LoadedImage frame = io::read_image(scene.frames.front());
    const int w = frame.pixels.width(), h = frame.pixels.height();
    try {
        check_points_inside(scene, w, h);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(o.scene + ": " + e.what());
    }
    if (scene.labels.size() > 65535) throw InvalidArgument(o.scene + ": more than 65535 labels");
    if (scene.labels.empty()) throw InvalidArgument(o.scene + ": labels: the scene has none; painting needs at least one");
    std::vector<ImageF> textures(scene.labels.size());
    for (std::size_t i = 0; i < scene.labels.size(); ++i)
        if (scene.labels[i].kind == LabelKind::texture) textures[i] = io::read_image(scene.labels[i].texture).pixels;

    std::unique_ptr<gpu::Context> context;
    const BackendUse use = o.backend.resolve("paint", context);
    const ops::Exec& exec = use.exec;
    const auto start = std::chrono::steady_clock::now();
    const ImageF grey = io::to_luminance(frame.pixels);  // RGBA line art composited on white paper
    const ImageI32 labels =
        paint::lazybrush(grey, track::scribbles_of_frame(scene, 1), static_cast<int>(scene.labels.size()), paint::LazyBrushParams{}, exec);
    const ImageF painted = paint::render_flat(render::lineart_of(frame.pixels),
                                              labels, scene.labels, textures);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    if (out_format == io::FileFormat::png)
        io::write_png(output, painted);
    else
        io::write_image(output, painted);
    if (!o.labels.empty()) {
        ImageF pass(w, h, 1);
        for (std::size_t i = 0; i < pass.data().size(); ++i) pass.data()[i] = static_cast<float>(labels.data()[i]) / 65535.0f;
        io::write_png(labels_out, pass, 16);
    }
    outputs.commit();
    std::printf("%s: %dx%d, %zu labels, %zu scribbles, painted on %s in %.1f ms%s%s\n", o.output.c_str(), w, h,
                scene.labels.size(), scene.scribbles.size(), use.decision.summary().c_str(), ms,
                o.labels.empty() ? "" : "; labels: ", o.labels.c_str());
    return 0;
}

}  // namespace

Command add_paint_command(CLI::App& app)
{
    auto o = std::make_shared<PaintOptions>();
    CLI::App* cmd = app.add_subcommand("paint", "Paint frame 1 of a scene from its scribbles (LazyBrush)");
    cmd->add_option("scene", o->scene, "scene file (.json, see the README)")->required();
    cmd->add_option("-o,--output", o->output, "the flat-painted frame: .png (8-bit RGB), .exr or .pfm")->required();
    cmd->add_option("--labels", o->labels, "also write the label pass: a 16-bit grey PNG of label indices");
    o->backend.add_option(*cmd);
    cmd->footer(
        "Every pixel gets the label of the scribbled region it lies in: regions are separated where the\n"
        "drawing's lines are (gaps of a few pixels do not leak when both sides have scribbles); pixels no\n"
        "scribble reaches get the scene's first label. The frame shows label colours and flat textures\n"
        "multiplied by the line art; transparent labels leave the paper. The backend runs the line prefilter\n"
        "(LoG); the cuts run on the CPU.");
    return {cmd, [o] { return run_paint(*o); }};
}

}  // namespace celkit::cli
