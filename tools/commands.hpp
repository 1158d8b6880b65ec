// The `celkit` subcommands: each registers its options on the CLI11 app and runs when selected.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "celkit/gpu/context.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/segment/segment.hpp"
#include "celkit/track/sequence.hpp"

#include "backend_policy.hpp"

namespace celkit::cli {

struct Command {
    CLI::App* app;
    std::function<int()> run;  // called after parsing when this subcommand was chosen
};

Command add_devices_command(CLI::App& app);
Command add_filter_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_paint_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_chain_command(CLI::App& app);
Command add_farm_command(CLI::App& app);
Command add_segment_command(CLI::App& app);
Command add_extract_command(CLI::App& app);
Command add_compose_command(CLI::App& app);
Command add_vectorize_command(CLI::App& app);

// Median of benchmark samples (cmd_bench.cpp).
double median(std::vector<double> v);

// `celkit bench laplace` (bench_laplace.cpp).
int run_bench_laplace(const std::vector<std::pair<int, int>>& sizes, int repeat, const std::vector<std::string>& methods);
Command add_diffuse_command(CLI::App& app);
Command add_distance_command(CLI::App& app);

// `celkit bench distance` (bench_distance.cpp).
int run_bench_distance(const std::vector<std::pair<int, int>>& sizes, int repeat);
// `celkit bench paint` (bench_paint.cpp).
int run_bench_paint(const std::vector<std::pair<int, int>>& sizes, int repeat);
// `celkit bench segment` (bench_segment.cpp).
int run_bench_segment(const std::vector<std::pair<int, int>>& sizes, int repeat);
int run_bench_compose(const std::filesystem::path& composition, int repeat);
// `celkit bench vectorize` (bench_vectorize.cpp).
int run_bench_vectorize(const std::vector<std::string>& images, const std::vector<std::pair<int, int>>& sizes,
                        int repeat);
// `celkit bench render` (bench_render.cpp).
int run_bench_render(const std::vector<std::pair<int, int>>& sizes, int repeat);
// `celkit bench animation` (bench_animation.cpp): frames 1..frames (>= 2) of the bundled sample (0: all).
int run_bench_animation(int frames, int repeat);

// What a command runs on and why; `decision.summary()` goes into its summary line.
// Backend choice shared by the subcommands: "auto", "cpu" or "gpu". CELKIT_VALIDATION=1 turns the
// validation layer on.
struct BackendChoice {
    std::string name = "auto";
    void add_option(CLI::App& command);
    // For a command running `operation` (a key of backend_policy.cpp's table): "auto" takes a GPU-type
    // device, a CPU implementation of Vulkan only where the table says it is faster, else the CPU (with a
    // note on stderr when Vulkan is unavailable). Creates the context for the GPU (kept in `context`).
    BackendUse resolve(std::string_view operation, std::unique_ptr<gpu::Context>& context) const;
    // For the benches, which time both paths side by side: the GPU whenever a Vulkan device exists.
    ops::Exec resolve(std::unique_ptr<gpu::Context>& context) const;
};

// Segmentation options shared by segment, extract and the commands built on them (segment_choice.cpp):
// --sigma, --supersample (when offered), --bandwidth, --background-area, --foreground, --background.
struct SegmentChoice {
    float sigma = 0.0f;
    int supersample = 4;
    float bandwidth = 8.0f;
    float background_area = 0.25f;
    std::vector<int> foreground, background;
    std::string cache;               // --cache DIR: segment/cache.hpp
    mutable bool from_cache = false;  // the last run() took its segmentation from the cache
    void add_options(CLI::App& command, bool offer_supersample);
    segment::SegmentParams params() const;
    // Segments `image` (read from `input`), or takes it from --cache; engine argument errors are
    // prefixed with `input` (the file name).
    segment::Segmentation run(const ImageF& image, const std::string& input, const ops::Exec& exec,
                              const segment::Progress& progress = {}) const;
};

// The animation chain's options shared by render, chain and farm slurm (chain_choice.cpp): --extrapolation.
struct ChainChoice {
    std::string extrapolation = "harmonic";
    void add_option(CLI::App& command);
    track::SequenceParams params() const;
    // The options text that keys the chain cache (track::Chain::use_cache): one spelling, so the entries
    // `celkit chain` writes serve `celkit render` and the other way round.
    std::string cache_options() const { return "extrapolation=" + extrapolation; }
};

// Refuses an output path whose extension is not `ext` (".png"), naming the option.
void require_extension(const std::string& path, const char* ext, const char* what);
// A CLI11 check: the text is a number for which `ok` holds (NaN fails any comparison), else "must be RULE".
CLI::Validator number_where(bool (*ok)(double), const std::string& rule);

}  // namespace celkit::cli
