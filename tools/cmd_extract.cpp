// `celkit extract IN.png --select SEL.json -o FRAGMENT.png`: segments the cartoon (segment/segment.hpp),
// selects regions (segment/select.hpp) and cuts the fragment out with its outline (segment/extract.hpp).
// Everything is computed and encoded before the first file is written (each write atomic), so a
// failure leaves no file.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "celkit/core/image_io.hpp"
#include "celkit/core/output_group.hpp"
#include "celkit/segment/cut.hpp"
#include "celkit/segment/extract.hpp"
#include "celkit/segment/select.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

struct ExtractOptions {
    std::string input, select, output, regions;
    int scale = 1;
    SegmentChoice segmentation;
    BackendChoice backend;
};

int run_extract(const ExtractOptions& o)
{
    require_extension(o.output, ".png", "-o");
    require_extension(o.regions, ".png", "--regions");
    io::OutputGroup outputs;  // all or nothing, checked before any work
    const std::filesystem::path output = outputs.stage(o.output, "-o");
    const std::filesystem::path regions_out = outputs.stage_optional(o.regions, "--regions");
    const segment::Selection selection = segment::load_selection(o.select);
    const io::LoadedImage in = io::read_image(o.input);

    std::unique_ptr<gpu::Context> context;
    const BackendUse use = o.backend.resolve("extract", context);
    const ops::Exec& exec = use.exec;
    const auto start = std::chrono::steady_clock::now();
    ProgressLine progress("celkit extract");
    const segment::Segmentation s =
        segment::apply_cuts(o.segmentation.run(in.pixels, o.input, exec, std::ref(progress)), selection.cuts);
    progress("extracting");
    std::vector<int> ids;
    try {
        ids = segment::select_regions(s, selection);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(o.select + ": " + e.what());
    }
    const segment::Fragment f = segment::extract_fragment(s, ids, exec);
    const ImageF fragment = segment::fragment_image(in.pixels, s, f, o.scale);
    ImageF regions;
    if (!o.regions.empty()) {
        const ImageI32 map = segment::fragment_regions(s, f, o.scale);
        regions = ImageF(map.width(), map.height(), 1);
        for (std::size_t p = 0; p < map.plane_size(); ++p)
            regions.data()[p] = static_cast<float>(map.data()[p]) / 65535.0f;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    int x0 = fragment.width(), y0 = fragment.height(), x1 = -1, y1 = -1;
    for (int y = 0; y < fragment.height(); ++y)
        for (int x = 0; x < fragment.width(); ++x)
            if (fragment.at(x, y, 3) > 0.0f) {
                x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
            }
    io::write_png(output, fragment, 8);
    if (!o.regions.empty()) io::write_png(regions_out, regions, 16);
    outputs.commit();

    std::string list;
    for (int id : f.regions) list += (list.empty() ? "" : ",") + std::to_string(id);
    progress.clear();
    std::printf(
        "%s: %zu of %zu regions selected (%s), outline %.2f px thick, fragment %dx%d at (%d, %d), "
        "extracted on %s in %.1f ms%s\n",
        o.input.c_str(), f.regions.size(), s.regions.size(), list.c_str(), f.outline_thickness, x1 - x0 + 1,
        y1 - y0 + 1, x0, y0, use.decision.summary().c_str(), ms,
        o.segmentation.from_cache ? " (segmentation from the cache)" : "");
    return 0;
}

}  // namespace

Command add_extract_command(CLI::App& app)
{
    auto o = std::make_shared<ExtractOptions>();
    CLI::App* cmd = app.add_subcommand("extract", "Cut a fragment (regions and their outline) out of a cartoon");
    cmd->add_option("input", o->input, "the cartoon (.png, .jpg, .exr, .pfm)")->required();
    cmd->add_option("--select", o->select, "selection JSON: points, scribbles and/or a curve (see the README)")
        ->required();
    cmd->add_option("-o,--output", o->output, "the fragment: RGBA PNG, transparent outside")->required();
    cmd->add_option("--scale", o->scale, "1: input size (anti-aliased edges); 4: the 4x segmentation grid")
        ->check(CLI::IsMember({1, 4}))
        ->capture_default_str();
    cmd->add_option("--regions", o->regions,
                    "16-bit PNG at the same scale: region ids of the fragment, 65535 on its outline, 0 outside");
    o->segmentation.add_options(*cmd, false);
    o->backend.add_option(*cmd);
    cmd->footer(
        "Selection (SEL.json): {\"points\": [[x, y], ...]} picks the regions under the points;\n"
        "{\"scribbles\": [[[x, y], ...], ...]} the regions the strokes cross; {\"curve\": [[x, y], ...],\n"
        "\"closed\": true} the regions mostly inside a (sloppy) closed curve, or with \"closed\": false the\n"
        "regions it crosses; \"cuts\": [[[x, y], ...], ...] cut the regions they cross first. Background regions\n"
        "are selected only with \"force\": true. The outline around the selection comes along at its local\n"
        "thickness (two distance fields; the backend runs them).");
    return {cmd, [o] { return run_extract(*o); }};
}

}  // namespace celkit::cli
