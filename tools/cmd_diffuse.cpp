// `celkit diffuse`: harmonic ("membrane") fill of the transparent parts of an image. Fully opaque pixels
// keep their colour (Dirichlet), every other pixel solves the Laplace equation with unit weights and zero
// flux at the image border (ops/laplace.hpp), so the known colours spread smoothly into the holes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/ops/laplace.hpp"
#include "commands.hpp"

namespace celkit::cli {

namespace {

struct DiffuseOptions {
    std::string input, output;
    double tolerance = ops::LaplaceParams{}.tolerance;
    std::string method;  // empty: direct on the CPU, multigrid on the GPU
    BackendChoice backend;
};

int run_diffuse(const DiffuseOptions& o)
{
    const io::FileFormat out_format = io::format_from_path(o.output);  // refuse before any work
    if (out_format == io::FileFormat::jpeg)
        throw IoError(o.output + ": JPEG output is not supported (use .png, .exr or .pfm)");
    const io::LoadedImage loaded = io::read_image(o.input);
    if (loaded.pixels.channels() != 2 && loaded.pixels.channels() != 4)
        throw InvalidArgument(o.input + " has no alpha channel (" + std::to_string(loaded.pixels.channels()) +
                              " channels): diffuse fills the pixels whose alpha is below 255");
    ops::LaplaceProblem problem;
    try {
        problem = ops::membrane_problem(loaded.pixels);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(o.input + ": " + e.what());
    }

    std::unique_ptr<gpu::Context> context;
    std::vector<gpu::PassTime> times;
    BackendUse use = o.backend.resolve("diffuse", context);
    ops::Exec& exec = use.exec;
    exec.pass_times = &times;
    ops::LaplaceParams params;
    params.tolerance = o.tolerance;
    if (!o.method.empty())
        params.method = ops::parse_laplace_method(o.method);
    else
        params.method = exec.backend == ops::Backend::gpu ? ops::LaplaceMethod::multigrid : ops::LaplaceMethod::direct;

    const auto start = std::chrono::steady_clock::now();
    const ops::LaplaceResult result = ops::solve_laplace(problem, params, exec);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    if (out_format == io::FileFormat::png) {
        ImageF rgba(result.solution.width(), result.solution.height(), 4, 1.0f);
        for (int c = 0; c < 3; ++c) {
            const auto from = result.solution.plane(c);
            std::copy(from.begin(), from.end(), rgba.plane(c).begin());
        }
        io::write_png(o.output, rgba, 8);  // clamps to [0, 1]
    } else {
        io::write_image(o.output, result.solution);
    }
    const ops::LaplaceReport& r = result.report;
    std::printf("%s: %dx%d, diffuse %s on %s, %d iterations, relative residual %.2e%s, %.1f ms", o.output.c_str(),
                result.solution.width(), result.solution.height(), ops::laplace_method_name(r.method),
                use.decision.summary().c_str(), r.iterations, r.relative_residual,
                r.converged ? "" : " (not converged)", ms);
    if (!times.empty()) {
        double gpu_ms = 0.0;
        for (const auto& t : times) gpu_ms += std::max(0.0, t.gpu_ms);
        std::printf(" (GPU %.2f ms)", gpu_ms);
    }
    std::printf("\n");
    return 0;
}

}  // namespace

Command add_diffuse_command(CLI::App& app)
{
    auto o = std::make_shared<DiffuseOptions>();
    CLI::App* cmd = app.add_subcommand("diffuse", "Harmonic (membrane) fill of the transparent pixels of an image");
    cmd->add_option("input", o->input, "input image with alpha (grey+alpha or RGBA .png, RGBA .exr)")->required();
    cmd->add_option("output", o->output, "output image: .png 8-bit RGBA (opaque), .exr/.pfm float RGB")->required();
    // > 0 on both backends: 0 (never converged) would only run to the iteration cap, and the GPU refuses it.
    cmd->add_option("--tolerance", o->tolerance, "relative residual target of the iterative methods, in (0, 1]")
        ->check(number_where([](double v) { return v > 0.0 && v <= 1.0; }, "in (0, 1]"))
        ->capture_default_str();
    cmd->add_option("--method", o->method,
                    "direct | cg | jacobi (CPU), multigrid | jacobi (GPU); default direct on the CPU, "
                    "multigrid on the GPU")
        ->check(CLI::IsMember({"direct", "cg", "multigrid", "jacobi"}));
    o->backend.add_option(*cmd);
    cmd->footer(
        "Pixels whose alpha is exactly 1 (255 in 8-bit files) keep their colour; every other pixel is solved\n"
        "for so that it is the average of its four neighbours (zero flux at the image border), per RGB\n"
        "channel. Grey input is filled as RGB. The output is fully opaque.");
    return {cmd, [o] { return run_diffuse(*o); }};
}

}  // namespace celkit::cli
