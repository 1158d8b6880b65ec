// `celkit chain [SCENE] --frames A-B --cache DIR`: the farm's first stage (README, "Rendering on a
// farm"). Carries frame 1's painting through frames 1..B (registration, carried scribbles, depth and
// texture coordinates, repaint: track::Chain) and stores every frame's state in the cache, where
// `celkit render --from-cache` on any node takes it. Sequential by nature; restartable and idempotent:
// a frame whose entry is in the cache (of this scene's bytes, frames, options and celkit version) and
// valid is loaded, not recomputed, so a killed run resumes where it stopped.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/track/chain.hpp"
#include "bundled.hpp"
#include "commands.hpp"
#include "frame_range.hpp"
#include "progress.hpp"

namespace celkit::cli {

namespace {

namespace fs = std::filesystem;

struct ChainOptions {
    std::string scene, cache, frames;
    ChainChoice chain;
    BackendChoice backend;
};

int run_chain(ChainOptions o)
{
    using Clock = std::chrono::steady_clock;
    if (o.scene.empty()) o.scene = sample_scene().string();
    if (fs::exists(o.cache) && !fs::is_directory(o.cache)) throw IoError(o.cache + ": --cache needs a directory");
    const Scene scene = load_scene(o.scene);
    const int n = static_cast<int>(scene.frames.size());
    const auto [first, last] = o.frames.empty() ? std::pair{1, n} : parse_range("--frames", o.frames, n);
    const io::LoadedImage frame1 = io::read_image(scene.frames.front());
    try {
        check_points_inside(scene, frame1.pixels.width(), frame1.pixels.height());
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(o.scene + ": " + e.what());
    }
    std::unique_ptr<gpu::Context> context;
    const BackendUse use = o.backend.resolve("render", context);
    track::Chain chain(scene, o.chain.params(), use.exec);
    fs::create_directories(o.cache);
    chain.use_cache(o.cache, o.scene, o.chain.cache_options(), last);
    ProgressLine line("celkit chain");
    const auto start = Clock::now();
    int loaded = 0, computed = 0;
    for (int k = 1; k <= last; ++k) {
        const auto t0 = Clock::now();
        const ImageF grey = io::to_luminance(k == 1 ? frame1.pixels : io::read_image(scene.frames[static_cast<std::size_t>(k - 1)]).pixels);
        std::string problem;
        // A valid entry is loaded (and checked against its checksums): the next frame may need it.
        if (chain.cached(k, grey, &problem)) {
            ++loaded;
        } else {
            if (!problem.empty()) {
                line.clear();
                std::fprintf(stderr, "celkit chain: warning: cache entry %s; recomputed\n", problem.c_str());
            }
            try {
                (void)chain.state(k, &grey, [&](std::string_view stage) {
                    line("frame " + std::to_string(k) + "/" + std::to_string(last) + " " + std::string(stage));
                });
            } catch (const InvalidArgument& e) {
                throw InvalidArgument(o.scene + ": " + e.what());
            }
            ++computed;
            line.clear();
            if (k >= first)
                std::printf("frame %d: computed in %.0f ms\n", k,
                            std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        chain.release_before(k);
    }
    line.clear();
    std::printf("%s: chain of frames 1-%d in %s (%d computed, %d already there) on %s in %.1f s\n",
                o.scene.c_str(), last, o.cache.c_str(), computed, loaded, use.decision.summary().c_str(),
                std::chrono::duration<double>(Clock::now() - start).count());
    return 0;
}

}  // namespace

Command add_chain_command(CLI::App& app)
{
    auto o = std::make_shared<ChainOptions>();
    CLI::App* cmd = app.add_subcommand("chain", "Carry frame 1's painting through a sequence into a cache (a farm's first stage)");
    cmd->add_option("scene", o->scene, "scene file (.json); default: the bundled sample");
    cmd->add_option("--frames", o->frames, "frames A-B (or K): the chain runs from frame 1 to B; default all");
    cmd->add_option("--cache", o->cache, "the cache directory the render stage reads (created if missing)")->required();
    o->chain.add_option(*cmd);
    o->backend.add_option(*cmd);
    cmd->footer(
        "Registers every frame to the one before as rigidly as possible, carries the scribbles, depth arrows\n"
        "and texture coordinates along and repaints, as `celkit render --frames` does before rendering, and\n"
        "stores each frame's state in --cache. Frames already there (same scene bytes, frames, options and\n"
        "celkit version) are checked and kept, so a run again resumes where the last one stopped. Then\n"
        "`celkit render SCENE --frames A-B --cache DIR --from-cache` renders any range on any machine.");
    return {cmd, [o] { return run_chain(*o); }};
}

}  // namespace celkit::cli
