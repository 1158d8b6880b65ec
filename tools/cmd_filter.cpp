// `celkit filter gaussian|log|log4x`: one operator on one image file, on the CPU or the GPU.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "celkit/core/image_io.hpp"
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/ops/log_filter.hpp"
#include "commands.hpp"

namespace celkit::cli {

namespace {

struct FilterOptions {
    std::string op;
    float sigma = 1.0f;
    std::string input, output;
    bool mask = false;
    float threshold = ops::LogMaskParams{}.threshold;
    int depth = 8;
    BackendChoice backend;
};

// PNG view of a signed response: 0.5 grey is zero, black/white the largest negative/positive value.
ImageF signed_visualisation(const ImageF& response)
{
    float peak = 0.0f;
    for (float v : response.data()) peak = std::max(peak, std::abs(v));
    ImageF out(response.width(), response.height(), response.channels());
    for (std::size_t i = 0; i < out.data().size(); ++i)
        out.data()[i] = peak > 0.0f ? 0.5f + 0.5f * response.data()[i] / peak : 0.5f;
    return out;
}

int run_filter(const FilterOptions& o)
{
    ops::check_sigma(o.sigma);
    const io::FileFormat out_format = io::format_from_path(o.output);  // refuse before any work
    if (out_format == io::FileFormat::jpeg) throw IoError(o.output + ": JPEG output is not supported (use .png, .exr or .pfm)");
    if (o.mask && o.op == "gaussian") throw InvalidArgument("--mask applies to log and log4x only");

    const io::LoadedImage loaded = io::read_image(o.input);
    std::unique_ptr<gpu::Context> context;
    std::vector<gpu::PassTime> times;
    BackendUse use = o.backend.resolve("filter " + o.op, context);
    ops::Exec& exec = use.exec;
    exec.pass_times = &times;

    const auto start = std::chrono::steady_clock::now();
    ImageF result;
    bool is_signed = false;
    if (o.op == "gaussian") {
        result = ops::gaussian_blur(loaded.pixels, {o.sigma}, exec);
    } else {
        const ImageF grey = io::to_luminance(loaded.pixels);
        result = ops::log_filter(grey, {o.sigma, o.op == "log4x" ? 4 : 1}, exec);
        is_signed = true;
        if (o.mask) {
            const ImageU8 m = ops::log_negative_mask(result, {o.threshold}, exec);
            result = ImageF(m.width(), m.height(), 1);
            std::transform(m.data().begin(), m.data().end(), result.data().begin(),
                           [](std::uint8_t v) { return static_cast<float>(v); });
            is_signed = false;
        }
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    if (out_format == io::FileFormat::png) {
        io::write_png(o.output, is_signed ? signed_visualisation(result) : result, o.depth);
    } else {
        io::write_image(o.output, result);
    }
    double gpu_ms = 0.0;
    for (const auto& t : times) gpu_ms += std::max(0.0, t.gpu_ms);
    std::printf("%s: %dx%dx%d, %s on %s, %.1f ms", o.output.c_str(), result.width(), result.height(), result.channels(),
                o.op.c_str(), use.decision.summary().c_str(), ms);
    if (!times.empty()) std::printf(" (GPU %.2f ms)", gpu_ms);
    std::printf("\n");
    return 0;
}

}  // namespace

Command add_filter_command(CLI::App& app)
{
    auto o = std::make_shared<FilterOptions>();
    CLI::App* cmd = app.add_subcommand("filter", "Gaussian blur, Laplacian of Gaussian, or 4x super-resolved LoG");
    cmd->add_option("operator", o->op, "gaussian | log | log4x")->required()->check(CLI::IsMember({"gaussian", "log", "log4x"}));
    cmd->add_option("input", o->input, "input image (.png, .jpg, .exr, .pfm)")->required();
    cmd->add_option("output", o->output, "output image: .exr/.pfm floats, .png an 8-bit view")->required();
    cmd->add_option("--sigma", o->sigma, "Gaussian scale in input pixels, 0.1 to 100")->required();
    cmd->add_flag("--mask", o->mask, "log/log4x: write the LoG-negative mask (1 = outline) instead of the response");
    cmd->add_option("--threshold", o->threshold, "--mask: response below -threshold counts as negative (finite, >= 0)")
        ->check(number_where([](double v) { return v >= 0.0 && std::isfinite(v); }, "finite and >= 0"))
        ->capture_default_str();
    cmd->add_option("--depth", o->depth, "PNG bit depth")->check(CLI::IsMember({8, 16}))->capture_default_str();
    o->backend.add_option(*cmd);
    cmd->footer(
        "gaussian blurs every channel; log and log4x convert to grey luminance in [0,1] first and write the\n"
        "scale-normalised response -sigma^2 * Laplacian(G * I) (dark lines negative; log4x on a 4x denser grid).\n"
        "PNG output of a response maps 0 to mid grey and the largest |response| to black/white.");
    return {cmd, [o] { return run_filter(*o); }};
}

}  // namespace celkit::cli
