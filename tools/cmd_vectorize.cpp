// `celkit vectorize IN.png -o OUT.svg`: segments the cartoon (segment/segment.hpp), optionally keeps a
// selected fragment (segment/select.hpp), fits the shared region boundaries with Bezier curves and
// writes SVG (vector/vectorize.hpp, vector/svg.hpp). The SVG is complete in memory before it is
// written (atomically), so a failure leaves no file.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "celkit/core/image_io.hpp"
#include "celkit/segment/cut.hpp"
#include "celkit/segment/extract.hpp"
#include "celkit/segment/select.hpp"
#include "celkit/vector/quality.hpp"
#include "celkit/vector/svg.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

struct VectorizeOptions {
    std::string input, output, select;
    double tolerance = vector::FitParams{}.tolerance;
    bool stats = false;
    SegmentChoice segmentation;
    BackendChoice backend;
};

double ms_since(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

int run_vectorize(const VectorizeOptions& o)
{
    require_extension(o.output, ".svg", "-o");
    segment::Selection selection;
    if (!o.select.empty()) selection = segment::load_selection(o.select);
    const io::LoadedImage in = io::read_image(o.input);

    std::unique_ptr<gpu::Context> context;
    const BackendUse use = o.backend.resolve("vectorize", context);
    const ops::Exec& exec = use.exec;
    const auto start = std::chrono::steady_clock::now();
    ProgressLine progress("celkit vectorize");
    const segment::Segmentation s =
        segment::apply_cuts(o.segmentation.run(in.pixels, o.input, exec, std::ref(progress)), selection.cuts);
    const double segment_ms = ms_since(start);

    vector::VectorParams params;
    params.fit.tolerance = o.tolerance;
    params.outline_colour = vector::outline_colour(s, in.pixels);
    segment::Fragment fragment;  // cut as by celkit extract
    if (!o.select.empty()) {
        try {
            params.regions = segment::select_regions(s, selection);
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(o.select + ": " + e.what());
        }
        fragment = segment::extract_fragment(s, params.regions, exec);
        params.fragment_mask = &fragment.dense_mask;
    }
    progress("vectorizing");
    const auto vector_start = std::chrono::steady_clock::now();
    const vector::VectorImage v = vector::vectorize(s, params);
    const std::string svg = vector::to_svg(v);
    const double vector_ms = ms_since(vector_start);
    io::write_file_atomic(o.output, std::as_bytes(std::span(svg.data(), svg.size())));

    const vector::VectorCounts n = vector::count(v);
    progress.clear();
    std::printf(
        "%s: %dx%d, %ld paths, %ld Bezier segments, tolerance %.4g px; %s %s in %.1f ms, "
        "vectorized in %.1f ms\n",
        o.output.c_str(), v.width, v.height, n.paths, n.segments, o.tolerance,
        o.segmentation.from_cache ? "segmentation from the cache, on" : "segmented on", use.decision.summary().c_str(),
        segment_ms, vector_ms);
    if (o.stats) {
        long layers[3] = {0, 0, 0};
        for (const vector::Shape& shape : v.shapes) ++layers[static_cast<int>(shape.layer)];
        std::printf("  paths            %ld (background %ld, foreground %ld, outlines %ld)\n", n.paths, layers[0],
                    layers[1], layers[2]);
        std::printf("  Bezier segments  %ld (%ld fitted, each shared boundary once)\n", n.segments, n.fitted);
        std::printf("  nodes            %ld (%d corners)\n", n.nodes, v.corners);
        if (params.regions.empty()) {
            const auto raster_start = std::chrono::steady_clock::now();
            const vector::Quality q = vector::measure_quality(v, in.pixels);
            std::printf("  raster error     %.2f%% of pixels off by > 0.15 (rasterized in %.1f ms)\n",
                        100.0 * q.raster_error, ms_since(raster_start));
            std::printf("  gap pixels       %ld\n", q.gap_pixels);
        } else {
            std::printf("  raster error     n/a for a fragment (%zu regions)\n", params.regions.size());
        }
        for (const auto& t : v.times) std::printf("  %-16s %.1f ms\n", t.name.c_str(), t.ms);
    }
    return 0;
}

}  // namespace

Command add_vectorize_command(CLI::App& app)
{
    auto o = std::make_shared<VectorizeOptions>();
    CLI::App* cmd =
        app.add_subcommand("vectorize", "Vectorize a cartoon to SVG: shared region boundaries, Bezier curves");
    cmd->add_option("input", o->input, "the cartoon (.png, .jpg, .exr, .pfm)")->required();
    cmd->add_option("-o,--output", o->output, "the SVG file")->required();
    cmd->add_option("--tolerance", o->tolerance, "largest distance of a curve from the smoothed boundary, input pixels")
        ->check(CLI::Range(0.01, 10.0))
        ->capture_default_str();
    cmd->add_option("--select", o->select, "selection JSON (as celkit extract): export only that fragment");
    cmd->add_flag("--stats", o->stats, "print paths, segments, nodes, raster error, gap pixels and stage times");
    o->segmentation.add_options(*cmd, true);
    o->backend.add_option(*cmd);
    cmd->footer(
        "Every boundary between two regions (or a region and an outline) is traced once on the 4x\n"
        "segmentation and fitted once (cubic Bezier, corners kept, straight runs as lines); both\n"
        "neighbours use the same curve, so there are no gaps. Outlines are filled shapes on top, in the\n"
        "median colour of the outline pixels. Groups: background, foreground, outlines.");
    return {cmd, [o] { return run_vectorize(*o); }};
}

}  // namespace celkit::cli
