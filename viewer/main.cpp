// `celkit-viewer [SCENE.json]`: the live preview of a scene's shaded, textured animation. Errors are one
// line on stderr with a non-zero exit, as for `celkit`.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>

#include "app.hpp"
#include "compose_app.hpp"
#include "bundled.hpp"
#include "heap_tuning.hpp"
#include "celkit/core/error.hpp"

int main(int argc, char** argv)
{
    celkit::cli::tune_heap_for_images(argv);
    namespace fs = std::filesystem;
    using celkit::viewer::AppOptions;
    CLI::App app{"celkit-viewer - live preview and editing of a celkit scene's shaded, textured animation, or\n"
                 "(--composition) the sketch interface that composes new drawings from fragments of cartoons\n"
                 "Scene keys: left/right frame, Home/End first/last, space play/pause, wheel zoom, right drag pan, F fit,\n"
                 "1 1:1; left drag: the chosen tool (light, scribble, erase, depth arrow); Ctrl+S saves the scene.\n"
                 "Composition keys: left drag: the chosen tool (select, force, cut, scribbles, move); Enter adds the\n"
                 "fragment; Ctrl+Z / Ctrl+Y undo / redo; Ctrl+S saves the composition (README, \"Composition mode\")"};
    app.set_version_flag("--version", "celkit-viewer " CELKIT_VERSION_TEXT);
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return std::string("celkit-viewer: error: ") + e.what() + " (see --help)\n";
    });
    AppOptions o;
    celkit::viewer::ComposeAppOptions co;
    std::string scene, screenshot, chain = "cpu", composition, canvas;
    app.add_option("scene", scene, "scene JSON (default: the bundled sample)");
    app.add_option("--frame", o.frame, "frame shown first (1-based)")->capture_default_str();
    app.add_option("--screenshot", screenshot,
                   "show --frame, write what the window shows to this PNG once the frame is ready, and exit");
    app.add_option("--script", o.script, "replay UI actions from this file (see the README), e.g. for tests")->check(CLI::ExistingFile);
    app.add_flag("--bench", o.bench,
                 "measure the interactive loop (scrubbing to frames not computed yet, dragging the light), print, exit");
    app.add_option("--timeout", o.timeout_s, "seconds --screenshot waits for its frame")->capture_default_str();
    app.add_option("--chain-backend", chain, "where the animation chain (registration, transfer, repaint) runs; rendering is always on the GPU")
        ->check(CLI::IsMember({"cpu", "gpu"}))
        ->capture_default_str();
    app.add_option("--solves", o.solves,
                   "where each frame's normal and rounding solves run: gpu (the device), cpu (the host, Eigen's "
                   "direct solves; the other passes stay on the device) or auto (the host when the device is a CPU "
                   "implementation of Vulkan, where the benches measured the host faster)")
        ->check(CLI::IsMember({"auto", "cpu", "gpu"}))
        ->capture_default_str();
    app.add_option("--composition", composition,
                   "composition mode: edit this composition file (celkit compose's format; it may not exist yet)");
    app.add_option("--canvas", canvas, "composition mode: the size of a new composition's canvas, WxH (default 720x576)");
    app.add_option("--source", co.source, "composition mode: the source cartoon shown first (default: the last fragment's)")
        ->check(CLI::ExistingFile);
    app.add_option("--backend", co.backend,
                   "composition mode: where segmentation, distance fields and warps run (auto: the policy of celkit "
                   "compose --backend auto)")
        ->check(CLI::IsMember({"auto", "cpu", "gpu"}))
        ->capture_default_str();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (!composition.empty()) {
            if (!scene.empty()) throw celkit::InvalidArgument("give a scene or --composition, not both");
            co.composition = composition;
            if (!canvas.empty()) {
                int w = 0, h = 0;
                char x = 0, extra = 0;
                if (std::sscanf(canvas.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 1 ||
                    h < 1 || w > 16384 || h > 16384)
                    throw celkit::InvalidArgument("--canvas " + canvas + ": expected WxH, each 1-16384 (e.g. 720x576)");
                co.canvas_width = w, co.canvas_height = h;
            }
            co.script = o.script;
            co.bench = o.bench;
            co.timeout_s = o.timeout_s;
            if (!screenshot.empty()) {
                co.screenshot = screenshot;
                if (co.screenshot.extension() != ".png") throw celkit::IoError(screenshot + ": the screenshot is written as .png");
            }
            const char* validation = std::getenv("CELKIT_VALIDATION");
            co.validation = validation && std::strcmp(validation, "0") != 0;
            return celkit::viewer::run_compose_app(co);
        }
        if (!canvas.empty() || !co.source.empty())
            throw celkit::InvalidArgument("--canvas and --source are options of the composition mode (--composition)");
        o.sample = scene.empty();
        o.scene = o.sample ? celkit::cli::sample_scene() : fs::path(scene);
        if (!fs::exists(o.scene))
            throw celkit::IoError(o.scene.string() + ": no such file" +
                                  (o.sample ? " (the bundled sample is missing: pass a scene file)" : ""));
        if (!screenshot.empty()) {
            o.screenshot = screenshot;
            if (o.screenshot.extension() != ".png") throw celkit::IoError(screenshot + ": the screenshot is written as .png");
            const fs::path dir = fs::absolute(o.screenshot).parent_path();
            if (!fs::is_directory(dir)) throw celkit::IoError(screenshot + ": no directory " + dir.string());
        }
        o.chain_backend = chain == "gpu" ? celkit::ops::Backend::gpu : celkit::ops::Backend::cpu;
        const char* validation = std::getenv("CELKIT_VALIDATION");
        o.validation = validation && std::strcmp(validation, "0") != 0;
        return celkit::viewer::run_app(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "celkit-viewer: error: %s\n", e.what());
        return 1;
    }
}
