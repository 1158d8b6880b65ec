// `celkit segment IN.png`: cartoon segmentation (segment/segment.hpp) into a 16-bit region label map,
// a foreground/background class map, a palette (JSON) and a flat-colour preview. Every output is
// computed and encoded before the first is written (each write atomic), so a failure leaves no file.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/core/output_group.hpp"
#include "celkit/segment/segment.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

struct SegmentOptions {
    std::string input, labels, classes, palette, preview;
    SegmentChoice segmentation;
    BackendChoice backend;
};

int run_segment(const SegmentOptions& o)
{
    require_extension(o.labels, ".png", "--labels");
    require_extension(o.classes, ".png", "--classes");
    require_extension(o.preview, ".png", "--preview");
    require_extension(o.palette, ".json", "--palette");
    io::OutputGroup outputs;  // all or nothing, checked before any work
    const std::filesystem::path labels_out = outputs.stage_optional(o.labels, "--labels"),
                                classes_out = outputs.stage_optional(o.classes, "--classes"),
                                palette_out = outputs.stage_optional(o.palette, "--palette"),
                                preview_out = outputs.stage_optional(o.preview, "--preview");
    const io::LoadedImage in = io::read_image(o.input);
    std::unique_ptr<gpu::Context> context;
    const BackendUse use = o.backend.resolve("segment", context);
    const ops::Exec& exec = use.exec;
    const auto start = std::chrono::steady_clock::now();
    ProgressLine progress("celkit segment");
    const segment::Segmentation s = o.segmentation.run(in.pixels, o.input, exec, std::ref(progress));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    const int w = s.labels.width(), h = s.labels.height();
    ImageF labels(w, h, 1), classes(w, h, 1);
    for (std::size_t p = 0; p < labels.plane_size(); ++p) {
        const std::int32_t l = s.labels.data()[p];
        labels.data()[p] = static_cast<float>(l) / 65535.0f;
        const bool fg = l > 0 && s.regions[l - 1].region_class == segment::RegionClass::foreground;
        classes.data()[p] = fg ? 1.0f / 255.0f : 0.0f;  // stored values 0 / 1
    }
    const std::string palette = segment::palette_json(s);
    const ImageF preview = o.preview.empty() ? ImageF() : segment::render_preview(s);
    if (!o.labels.empty()) io::write_png(labels_out, labels, 16);
    if (!o.classes.empty()) io::write_png(classes_out, classes, 8);
    if (!o.palette.empty()) io::write_file_atomic(palette_out, std::as_bytes(std::span(palette.data(), palette.size())));
    if (!o.preview.empty()) io::write_png(preview_out, preview, 8);
    outputs.commit();

    int fg = 0;
    for (const auto& r : s.regions) fg += r.region_class == segment::RegionClass::foreground;
    progress.clear();
    std::printf("%s: %dx%d, sigma %.2f, %zu regions (%d foreground, %zu colours), %s %s in %.1f ms\n",
                o.input.c_str(), w, h, s.sigma, s.regions.size(), fg, s.palette.size(),
                o.segmentation.from_cache ? "from the segmentation cache, on" : "segmented on", use.decision.summary().c_str(),
                ms);
    return 0;
}

}  // namespace

Command add_segment_command(CLI::App& app)
{
    auto o = std::make_shared<SegmentOptions>();
    CLI::App* cmd = app.add_subcommand("segment", "Segment a cartoon frame into outlines and regions (Sykora et al.)");
    cmd->add_option("input", o->input, "the frame (.png, .jpg, .exr, .pfm)")->required();
    cmd->add_option("--labels", o->labels, "16-bit grey PNG of region ids at input resolution (0 = outline)");
    cmd->add_option("--classes", o->classes, "8-bit grey PNG: 1 foreground, 0 background and outlines");
    cmd->add_option("--palette", o->palette, "JSON: per region id its clustered colour, class and area");
    cmd->add_option("--preview", o->preview, "PNG: regions in their clustered colours, outlines black");
    o->segmentation.add_options(*cmd, true);
    o->backend.add_option(*cmd);
    cmd->footer(
        "Outlines: the negative LoG response at 4x resolution, grown from the darkest pixels and\n"
        "authenticated on the sharpened image; the dark core of a stroke up to 16 px wide is outline too.\n"
        "Regions: the 4-connected areas between outlines. Textured regions, the paper and large regions\n"
        "touching the image border are background. Equal colours get one palette colour (mean shift in CIELab).\n"
        "The backend runs the LoG passes; fills, labelling and clustering run on the CPU.");
    return {cmd, [o] { return run_segment(*o); }};
}

}  // namespace celkit::cli
