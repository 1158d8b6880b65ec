// Segmentation options shared by the subcommands (see commands.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "celkit/core/error.hpp"
#include "celkit/segment/cache.hpp"
#include "commands.hpp"

namespace celkit::cli {

void SegmentChoice::add_options(CLI::App& command, bool offer_supersample)
{
    command.add_option("--sigma", sigma, "LoG sigma in pixels (default: fitted to the outline thickness)")
        ->check(CLI::Range(0.3f, 20.0f));
    if (offer_supersample)
        command.add_option("--supersample", supersample, "outline detection grid: 4 (sub-pixel) or 1 (huge images)")
            ->check(CLI::IsMember({1, 4}))
            ->capture_default_str();
    command.add_option("--bandwidth", bandwidth, "mean-shift bandwidth in CIELab units (delta E)")
        ->check(CLI::Range(0.1f, 200.0f))
        ->capture_default_str();
    command.add_option("--background-area", background_area, "regions above this fraction of the image that touch its border are background")
        ->check(CLI::Range(0.0f, 1.0f))
        ->capture_default_str();
    command.add_option("--foreground", foreground, "region ids forced to foreground")->delimiter(',');
    command.add_option("--background", background, "region ids forced to background")->delimiter(',');
    command.add_option("--cache", cache,
                       "keep segmentations in DIR, keyed by the image's bytes and these options: the next command on "
                       "the same image skips segmenting (safe to share between processes, to delete any time)");
}

segment::SegmentParams SegmentChoice::params() const
{
    segment::SegmentParams p;
    p.sigma = sigma;
    p.supersample = supersample;
    p.colour.bandwidth = bandwidth;
    p.classify.background_area = background_area;
    for (int id : foreground)
        if (std::find(background.begin(), background.end(), id) != background.end())
            throw InvalidArgument("--foreground and --background both name region " + std::to_string(id));
    for (int id : foreground) p.classify.overrides[id] = segment::RegionClass::foreground;
    for (int id : background) p.classify.overrides[id] = segment::RegionClass::background;
    return p;
}

segment::Segmentation SegmentChoice::run(const ImageF& image, const std::string& input, const ops::Exec& exec,
                                         const segment::Progress& progress) const
{
    try {
        if (cache.empty()) return segment::segment(image, params(), exec, progress);
        return segment::cached_segment(cache, input, image, params(), exec, progress, &from_cache,
                                       [](const std::string& warning) { std::fprintf(stderr, "celkit: warning: %s\n", warning.c_str()); });
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(input + ": " + e.what());
    }
}

void require_extension(const std::string& path, const char* ext, const char* what)
{
    if (path.empty()) return;
    const std::string e = std::filesystem::path(path).extension().string();
    if (e != ext) throw IoError(path + ": " + what + " must be a " + ext + " file");
}

CLI::Validator number_where(bool (*ok)(double), const std::string& rule)
{
    return CLI::Validator(
        [ok, rule](const std::string& text) {
            double v = 0.0;
            try {
                v = std::stod(text);
            } catch (const std::exception&) {
                return std::string("not a number");
            }
            return ok(v) ? std::string() : "must be " + rule;
        },
        rule);
}

}  // namespace celkit::cli
