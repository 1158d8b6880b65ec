// `celkit distance`: distance transform of the line art of an image (ops/distance.hpp): per pixel the
// Euclidean distance in pixels to the nearest feature pixel (dark pixels, or the non-zero pixels of a
// mask), optionally signed, and the coordinates of that nearest feature.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/core/output_group.hpp"
#include "celkit/ops/distance.hpp"
#include "commands.hpp"

namespace celkit::cli {

namespace {

struct DistanceOptions {
    std::string input, output, nearest;
    float threshold = 0.5f;
    std::string method = "exact";
    bool signed_distance = false;
    bool mask = false;
    bool allow_empty = false;
    BackendChoice backend;
};

// Largest finite |distance| (0 when there is none).
float max_finite(const ImageF& distance)
{
    float peak = 0.0f;
    for (float v : distance.data())
        if (std::isfinite(v)) peak = std::max(peak, std::abs(v));
    return peak;
}

// PNG view: distance / max finite distance (infinite: white); signed: 0.5 grey is the boundary, black
// the deepest inside, white the farthest outside.
ImageF visualisation(const ImageF& distance, bool signed_distance)
{
    const float peak = max_finite(distance);
    ImageF out(distance.width(), distance.height(), 1);
    for (std::size_t i = 0; i < out.data().size(); ++i) {
        const float d = distance.data()[i];
        const float unit = std::isinf(d) ? (d > 0 ? 1.0f : -1.0f) : (peak > 0.0f ? d / peak : 0.0f);
        out.data()[i] = signed_distance ? 0.5f + 0.5f * unit : unit;
    }
    return out;
}

int run_distance(const DistanceOptions& o)
{
    // Refuse before any work: output formats, method and backend.
    const io::FileFormat out_format = io::format_from_path(o.output);
    if (out_format == io::FileFormat::jpeg)
        throw IoError(o.output + ": JPEG output is not supported (use .exr or .pfm, or .png for a view)");
    if (!o.nearest.empty()) {
        const io::FileFormat f = io::format_from_path(o.nearest);
        if (f != io::FileFormat::exr && f != io::FileFormat::pfm)
            throw IoError(o.nearest + ": --nearest needs .exr or .pfm (float pixel coordinates x, y)");
    }
    io::OutputGroup outputs;  // all or nothing; two names of one file are refused here
    const std::filesystem::path output = outputs.stage(o.output, "the output");
    const std::filesystem::path nearest = outputs.stage_optional(o.nearest, "--nearest");
    const ops::DistanceMethod method = ops::parse_distance_method(o.method);
    BackendChoice backend = o.backend;
    if (method == ops::DistanceMethod::jfa) {
        if (backend.name == "cpu") throw InvalidArgument("--method jfa runs on the GPU backend (use --backend gpu)");
        backend.name = "gpu";
    } else if (method == ops::DistanceMethod::chamfer) {
        if (backend.name == "gpu")
            throw InvalidArgument("--method chamfer runs on the CPU backend (use --backend cpu)");
        backend.name = "cpu";
    }

    const io::LoadedImage loaded = io::read_image(o.input);
    const ImageU8 features =
        o.mask ? ops::features_nonzero(loaded.pixels) : ops::features_below(loaded.pixels, o.threshold);
    std::size_t feature_count = 0;
    for (std::uint8_t v : features.data()) feature_count += v != 0;
    char threshold[32];
    std::snprintf(threshold, sizeof threshold, "%g", static_cast<double>(o.threshold));
    const std::string feature_rule = o.mask ? "non-zero" : std::string("luminance < ") + threshold;
    if (feature_count == 0 && !o.allow_empty)
        throw InvalidArgument(o.input + ": no feature pixel (" + feature_rule +
                              "); --allow-empty writes infinite distances");
    if (o.signed_distance && feature_count == features.data().size() && !o.allow_empty)
        throw InvalidArgument(o.input + ": every pixel is a feature (" + feature_rule +
                              "), so --signed has no outside; --allow-empty writes -inf");

    std::unique_ptr<gpu::Context> context;
    std::vector<gpu::PassTime> times;
    BackendUse use = backend.resolve("distance", context);
    if (o.backend.name == "auto" && method != ops::DistanceMethod::exact)  // the method chose, not auto
        use.decision.reason = std::string(ops::distance_method_name(method)) + " runs on the " +
                              (method == ops::DistanceMethod::jfa ? "GPU only" : "CPU only");
    ops::Exec& exec = use.exec;
    exec.pass_times = &times;
    ops::DistanceParams params;
    params.method = method;
    params.signed_distance = o.signed_distance;
    params.nearest = !o.nearest.empty();
    params.allow_empty = o.allow_empty;

    const auto start = std::chrono::steady_clock::now();
    ops::DistanceResult result = ops::distance_transform(features, params, exec);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    if (out_format == io::FileFormat::png)
        io::write_png(output, visualisation(result.distance, o.signed_distance), 8);
    else
        io::write_image(output, result.distance);
    if (!o.nearest.empty()) {
        if (io::format_from_path(o.nearest) == io::FileFormat::pfm) {
            ImageF xy0(result.nearest.width(), result.nearest.height(), 3, 0.0f);  // PFM holds 1 or 3 channels
            for (int c = 0; c < 2; ++c) std::ranges::copy(result.nearest.plane(c), xy0.plane(c).begin());
            io::write_pfm(nearest, xy0);
        } else {
            io::write_exr(nearest, result.nearest);
        }
    }
    outputs.commit();

    std::printf("%s: %dx%d, %sdistance %s on %s, %zu feature pixels, max %s%.2f px, %.1f ms", o.output.c_str(),
                result.distance.width(), result.distance.height(), o.signed_distance ? "signed " : "",
                ops::distance_method_name(method), use.decision.summary().c_str(), feature_count,
                o.signed_distance ? "|distance| " : "distance ", static_cast<double>(max_finite(result.distance)), ms);
    if (!times.empty()) {
        double gpu_ms = 0.0;
        for (const auto& t : times) gpu_ms += std::max(0.0, t.gpu_ms);
        std::printf(" (GPU %.2f ms)", gpu_ms);
    }
    if (!o.nearest.empty()) std::printf("; nearest: %s", o.nearest.c_str());
    std::printf("\n");
    return 0;
}

}  // namespace

Command add_distance_command(CLI::App& app)
{
    auto o = std::make_shared<DistanceOptions>();
    CLI::App* cmd =
        app.add_subcommand("distance", "Distance transform of line art: distance to the nearest dark pixel");
    cmd->add_option("input", o->input, "input image (.png, .jpg, .exr, .pfm)")->required();
    cmd->add_option("output", o->output, "distances: .exr/.pfm floats in pixels, .png a normalised 8-bit view")
        ->required();
    cmd->add_option("--threshold", o->threshold, "feature pixels: grey luminance below this, in [0, 1]")
        ->check(CLI::Range(0.0f, 1.0f))
        ->capture_default_str();
    cmd->add_option("--method", o->method, "exact (CPU, GPU), jfa (GPU, approximate), chamfer (CPU, 5-7-11)")
        ->check(CLI::IsMember({"exact", "jfa", "chamfer"}))
        ->capture_default_str();
    cmd->add_flag("--signed", o->signed_distance, "negative inside the features (distance to the nearest non-feature)");
    cmd->add_option("--nearest", o->nearest, "also write the nearest feature's (x, y) per pixel (.exr or .pfm)");
    cmd->add_flag("--mask", o->mask, "feature pixels: the non-zero pixels of the input (any channel)");
    cmd->add_flag("--allow-empty", o->allow_empty, "no feature pixel: infinite distances instead of an error");
    o->backend.add_option(*cmd);
    cmd->footer(
        "Distances are Euclidean, in pixels between pixel centres, 0 on the features. With --signed the\n"
        "features get minus the distance to the nearest non-feature pixel (the boundary lies between -1 and\n"
        "+1). --nearest writes 2 float channels (x, y) of a nearest feature (ties: any one), in EXR as R, G;\n"
        "PFM has 3 channels (x, y, 0). The PNG view maps distance / max distance to grey (signed: 0.5 grey\n"
        "is the boundary). With --backend auto, jfa runs on the GPU and chamfer on the CPU.");
    return {cmd, [o] { return run_distance(*o); }};
}

}  // namespace celkit::cli
