// `celkit`: the command line of the toolkit. Errors from the engine are caught here and printed as one
// line on stderr. Exit codes (README, "Command line"): 0 done, 1 bad input or a failed read/write,
// 2 usage (an unknown option, a missing argument), 3 the Vulkan device failed or is missing.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "celkit/core/pixel_budget.hpp"
#include "celkit/gpu/check.hpp"
#include "commands.hpp"
#include "heap_tuning.hpp"
#include "progress.hpp"

int main(int argc, char** argv)
{
    celkit::cli::tune_heap_for_images(argv);
    CLI::App app{"celkit - texturing, shading and re-composition of hand-drawn cartoons (Vulkan compute)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "celkit " CELKIT_VERSION_TEXT);
    // The pixel budget (core/pixel_budget.hpp), accepted before or after the subcommand.
    std::string max_pixels;
    app.add_option("--max-pixels", max_pixels,
                   "most pixels of any one image a command allocates (inputs, the 4x grid, canvases), e.g. 64M; "
                   "default CELKIT_MAX_PIXELS or 64M");
    bool quiet = false;
    app.add_flag("-q,--quiet", quiet,
                 "no progress line and nothing on stdout (errors still on stderr); progress shows only on a terminal");
    app.fallthrough();
    // One line per error, as for engine errors below.
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return std::string("celkit: error: ") + e.what() + " (see --help)\n";
    });
    const std::vector<celkit::cli::Command> commands{
        celkit::cli::add_devices_command(app), celkit::cli::add_filter_command(app),
        celkit::cli::add_diffuse_command(app), celkit::cli::add_distance_command(app), celkit::cli::add_paint_command(app),
        celkit::cli::add_render_command(app), celkit::cli::add_chain_command(app),
        celkit::cli::add_farm_command(app), celkit::cli::add_segment_command(app), celkit::cli::add_extract_command(app),
        celkit::cli::add_compose_command(app),
        celkit::cli::add_vectorize_command(app),
        celkit::cli::add_bench_command(app)};
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int printed = app.exit(e);  // --help and --version print and succeed
        return printed == 0 ? 0 : 2;
    }
    try {
        if (!max_pixels.empty()) celkit::set_max_pixels(celkit::parse_pixel_count(max_pixels, "--max-pixels"));
        if (quiet) {
            celkit::cli::ProgressLine::set_quiet(true);
            if (!std::freopen("/dev/null", "w", stdout)) throw celkit::IoError("--quiet: cannot redirect stdout");
        }
        for (const auto& command : commands)
            if (command.app->parsed()) return command.run();
        return 2;
    } catch (const celkit::gpu::VulkanUnavailable& e) {
        std::fprintf(stderr, "celkit: error: %s\n", e.what());
        return 3;
    } catch (const celkit::gpu::VulkanError& e) {
        std::fprintf(stderr, "celkit: error: %s\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "celkit: error: %s\n", e.what());
        return 1;
    }
}
