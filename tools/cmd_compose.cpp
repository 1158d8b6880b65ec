// `celkit compose COMPOSITION.json -o OUT.png`: a new drawing from fragments of existing cartoons
// (compose/composition.hpp). The output is encoded and written atomically once everything succeeded.
#include <chrono>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include "celkit/compose/composition.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/output_group.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

struct ComposeOptions {
    std::string composition, output, svg;
    compose::ComposeParams params;
    SegmentChoice segmentation;
    BackendChoice backend;
};

int run_compose(const ComposeOptions& o)
{
    require_extension(o.output, ".png", "-o");
    require_extension(o.svg, ".svg", "--svg");
    io::OutputGroup outputs;  // all or nothing, checked before any work
    const std::filesystem::path output = outputs.stage(o.output, "-o");
    const std::filesystem::path svg = outputs.stage_optional(o.svg, "--svg");
    const compose::Composition c = compose::load_composition(o.composition);
    std::unique_ptr<gpu::Context> context;
    const BackendUse use = o.backend.resolve("compose", context);
    const ops::Exec& exec = use.exec;
    const auto start = std::chrono::steady_clock::now();
    compose::ComposeParams params = o.params;
    params.svg = !o.svg.empty();
    params.segment_cache = o.segmentation.cache;
    compose::ComposeResult r;
    ProgressLine progress("celkit compose");
    try {
        r = compose::render_composition(c, o.segmentation.params(), params, exec, std::ref(progress));
    } catch (const InvalidArgument& e) {  // a value only the sources can judge: name the file too
        throw InvalidArgument(o.composition + ": " + e.what());
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    progress.clear();
    for (const std::string& w : r.warnings) std::fprintf(stderr, "celkit compose: warning: %s\n", w.c_str());
    io::write_png(output, r.image, 8);
    if (!o.svg.empty()) io::write_file_atomic(svg, std::as_bytes(std::span(r.svg.data(), r.svg.size())));
    outputs.commit();
    progress.clear();
    const std::string cached =
        o.segmentation.cache.empty() ? "" : ", " + std::to_string(r.sources_cached) + " segmentation(s) from the cache";
    std::printf("%s: %zu fragments from %zu sources on a %dx%d canvas%s, composed on %s in %.1f ms\n",
                o.composition.c_str(), r.fragments.size(), r.sources.size(), c.width, c.height, cached.c_str(),
                use.decision.summary().c_str(), ms);
    return 0;
}

}  // namespace

Command add_compose_command(CLI::App& app)
{
    auto o = std::make_shared<ComposeOptions>();
    CLI::App* cmd = app.add_subcommand("compose", "Compose a new drawing from fragments of cartoons (warp scribbles)");
    cmd->add_option("composition", o->composition, "the composition file (JSON, see the README)")->required();
    cmd->add_option("-o,--output", o->output, "the drawing (PNG)")->required();
    cmd->add_option("--svg", o->svg, "also the drawing as vectors (SVG 1.1): each fragment's curves, warped");
    cmd->add_option("--tolerance", o->params.fit.tolerance, "--svg: curve fitting tolerance in pixels")
        ->check(CLI::Range(0.01, 10.0))
        ->capture_default_str();
    cmd->add_option("--morph-a", o->params.morph.a, "Beier-Neely a: how tightly the warp follows the lines (pixels)")
        ->check(CLI::Range(0.01f, 100.0f))
        ->capture_default_str();
    cmd->add_option("--morph-b", o->params.morph.b, "Beier-Neely b: how fast a line's influence falls off")
        ->check(CLI::Range(0.5f, 2.0f))
        ->capture_default_str();
    cmd->add_option("--morph-p", o->params.morph.p, "Beier-Neely p: how much longer lines weigh more")
        ->check(CLI::Range(0.0f, 1.0f))
        ->capture_default_str();
    cmd->add_option("--antialias", o->params.morph.supersample, "samples per pixel along each axis")
        ->check(CLI::Range(1, 8))
        ->capture_default_str();
    o->segmentation.add_options(*cmd, false);
    o->backend.add_option(*cmd);
    cmd->footer(
        "Each fragment is cut out of its source (as celkit extract) and placed by its mode: \"warp\" follows\n"
        "the target scribble (stretching along it), \"uniform\" first scales the fragment uniformly so the\n"
        "source scribble has the target's length, \"rigid\" translates, rotates, scales, flips or mirrors it.\n"
        "Later fragments lie on top. The backend runs the distance fields and the metamorphosis.");
    return {cmd, [o] { return run_compose(*o); }};
}

}  // namespace celkit::cli
