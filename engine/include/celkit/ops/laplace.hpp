// Laplace/Poisson solves on masked 2D grids with per-edge weights and mixed boundary conditions: the
// membrane fills behind Lumo normals, texture rounding and texture-coordinate extrapolation.
//
// Each pixel is free, Dirichlet (value given) or outside (ignored). The edge between pixel i and its
// right / lower neighbour j has weight w_ij >= 0 (weights channel 0 / 1 at i); edges touching an
// outside pixel or leaving the grid do not exist, and w = 0 cuts the domain (zero flux: Neumann).
// Free pixels satisfy  sum_j w_ij (f_j - f_i) = b_i  for every channel (1-4, solved together).
//
// Gauge: a connected component of non-outside pixels (joined by edges with w > 0) that has no Dirichlet
// pixel determines f only up to a constant. Its first pixel in scan order (the "anchor") is held at its
// initial value (params.initial, else 0) and b is made consistent by subtracting its mean over the
// component's free pixels (the least-squares solution), so every equation holds and a Laplace component
// without Dirichlet data is constant at the anchor's initial value. Both backends use this gauge.
//
// Residual: with Dirichlet values and anchors moved to the right-hand side the free pixels solve
// A f = c (A symmetric positive definite). The relative residual of a channel is ||c - A f||_2 / ||c||_2
// over free pixels (the absolute ||c - A f||_2 when c = 0), reported as the maximum over channels.
//
// Edge weights are half precision: the GPU packs a pixel's kind and its two edge weights into one
// 32-bit word, so both backends first round every weight to the nearest fp16 value (11 significant
// bits; apply_gauge() does it) and solve that same problem. Weights above 65504 are refused; weights
// below 2^-24 become 0, a cut.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::gpu {
class Buffer;
class GpuImage;
}

namespace celkit::ops {

enum class PixelKind : std::uint8_t { outside = 0, free = 1, dirichlet = 2 };

struct LaplaceProblem {
    ImageU8 kind;    // 1 channel of PixelKind values; defines the grid size
    ImageF weights;  // 2 channels: right and down edge weights; empty = all 1
    ImageF values;   // 1-4 channels: Dirichlet values (read at Dirichlet pixels only)
    ImageF rhs;      // b, same channels as values (read at free pixels only); empty = 0 (Laplace)

    int width() const { return kind.width(); }
    int height() const { return kind.height(); }
    int channels() const { return values.channels(); }
};

// All pixels free, unit weights, zero values and no right-hand side.
LaplaceProblem make_laplace_problem(int width, int height, int channels);

// The membrane ("diffuse") fill of an image with alpha (2 or 4 channels): fully opaque pixels (alpha
// 1.0) are Dirichlet with their colour (grey replicated to RGB), the rest free; 3 channels, unit
// weights. InvalidArgument without an alpha channel or without any opaque pixel.
LaplaceProblem membrane_problem(const ImageF& image);

// InvalidArgument naming the field when shapes disagree, a kind is unknown, or a weight is negative,
// not finite or above the fp16 range (65504) (values and rhs must be finite too).
void validate(const LaplaceProblem& problem);

// The nearest half-precision value of a weight (round to nearest even), as a float.
float quantize_weight(float w);

enum class LaplaceMethod {
    direct,     // CPU: Eigen SimplicialLDLT on the assembled system (the reference)
    cg,         // CPU: Eigen ConjugateGradient (diagonal preconditioner)
    multigrid,  // GPU: conjugate gradients preconditioned by a black-box multigrid V-cycle
    jacobi,     // GPU: damped Jacobi iteration (baseline; slow, capped by max_iterations)
};
LaplaceMethod parse_laplace_method(const std::string& name);
const char* laplace_method_name(LaplaceMethod method);

struct LaplaceParams {
    LaplaceMethod method = LaplaceMethod::multigrid;  // the CPU backend maps multigrid -> direct
    double tolerance = 1e-5;                          // relative residual target (see above); ignored by `direct`
    int max_iterations = 0;                           // 0 = default: 100 cycles (multigrid), 5000 (cg), 20000 (jacobi)
    float jacobi_omega = 0.8f;                        // damping of the Jacobi baseline
    // Multigrid: tolerances below this use mixed precision (iterative refinement with the residual and
    // the solution in fp64); at or above it everything is fp32, whose residual floors near 1e-6..1e-5.
    double fp32_floor = 1e-5;
    // Warm start: the previous solution (same size and channels), e.g. the last frame's while
    // scrubbing. Free pixels start from it; anchors of Dirichlet-free components keep its value.
    const ImageF* initial = nullptr;
    int check_every = 0;  // GPU: iterations per submit between residual checks (0 = method default)
};

struct LaplaceReport {
    LaplaceMethod method = LaplaceMethod::direct;
    int iterations = 0;  // cycles / CG or Jacobi iterations (0 for direct)
    // True residual (recomputed, not the iteration's estimate), max over channels, of the solution in the
    // solver's working precision: fp64 for direct, cg and mixed-precision multigrid, fp32 otherwise
    // (computed in fp64 arithmetic where the device has it). The returned fp32 image adds its rounding
    // (half an ulp per pixel): relative_residuals() of it floors near 1e-7..1e-6.
    double relative_residual = 0.0;
    bool converged = false;  // relative_residual <= tolerance (always true for direct)
    bool mixed_precision = false;
    int levels = 0;  // multigrid levels
    int free_pixels = 0;
    int gauge_components = 0;  // components that got an anchor
};

struct LaplaceResult {
    ImageF solution;  // free pixels solved, Dirichlet pixels = values, outside pixels = 0
    LaplaceReport report;
};

LaplaceResult solve_laplace(const LaplaceProblem& problem, const LaplaceParams& params, const Exec& exec);
LaplaceResult solve_laplace_cpu(const LaplaceProblem& problem, const LaplaceParams& params);
LaplaceResult solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params, gpu::Context& context,
                                std::vector<gpu::PassTime>* pass_times = nullptr);

// A GPU solver's state kept between solves: the multigrid hierarchy (prolongations, Galerkin operators,
// the coarsest factor) of the last operator solved, and its vectors. A solve whose operator (box,
// kinds after the gauge, weights) is the one cached skips the multigrid setup: new Dirichlet values, a
// new right-hand side, another initial guess or the next channel cost only their upload. Not
// thread-safe; one per solve site (the render keeps one per Laplace problem of a frame).
class LaplaceGpuCache {
public:
    LaplaceGpuCache();
    ~LaplaceGpuCache();
    LaplaceGpuCache(LaplaceGpuCache&&) noexcept;
    LaplaceGpuCache& operator=(LaplaceGpuCache&&) noexcept;
    int setups() const;  // hierarchy builds so far (for tests and benches)
    struct Impl;
    Impl& impl();

private:
    std::unique_ptr<Impl> impl_;
};

LaplaceResult solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params, gpu::Context& context,
                                std::vector<gpu::PassTime>* pass_times, LaplaceGpuCache* cache);

// The GPU solve on device-resident images, for pipelines that keep a frame on the GPU between passes
// (the render's GPU path). `problem` (on the host, full-frame) gives the kinds, Dirichlet values and
// rhs; the edge weights come from `weights` when given (2 channels; problem.weights then only says which
// edges exist, for the gauge, and `weights_key` names their contents: a cache hit needs the same
// non-zero key) and the initial guess from `initial` when given (else params.initial, from the host).
// The solution goes into channels 0 .. C-1 of `solution` (C to 4 channels) at free and Dirichlet
// pixels; its other pixels keep their contents; nothing per pixel is read back. With a device initial
// guess the gauge's anchors take 0, the cold-start value. The level is the bounding box of the
// non-outside pixels, as solve_laplace() crops.
// Recording: the work already in `rec` runs with the solver's first submit; the solver submits with
// rec.flush() when it reads its convergence scalars and leaves the copy into `solution` recorded, for
// the caller to continue and submit. The report's residual is the solver's (see LaplaceReport).
struct LaplaceDeviceIo {
    const gpu::GpuImage* weights = nullptr;
    const gpu::GpuImage* initial = nullptr;
    const gpu::GpuImage* solution = nullptr;
    LaplaceGpuCache* cache = nullptr;
    std::uint64_t weights_key = 0;
    // One submit (device problems, fp32 multigrid: tolerance >= fp32_floor): the solve records a budget
    // of iterations sized to the cached operator's last solve, which the device stops at convergence,
    // and never flushes; the report goes to *deferred once the caller has submitted (until then its
    // iterations are -1). A solve that needed more is reported not converged: re-solve it without.
    // Other solves ignore this and report as usual.
    LaplaceReport* deferred = nullptr;
};
LaplaceReport solve_laplace_gpu(const LaplaceProblem& problem, const LaplaceParams& params, gpu::Recorder& rec,
                                const LaplaceDeviceIo& io, std::vector<gpu::PassTime>* pass_times = nullptr);

// A problem built on the device, for pipelines whose problems come from resident images (the render
// builds its own from the resident labels: render/problems_gpu.hpp): full-frame buffers, gauged already
// (every component of non-outside pixels holds a Dirichlet pixel, as apply_gauge() leaves it) and without
// a right-hand side. The level is the box [x0, x0 + box_width) x [y0, y0 + box_height), which must
// hold every non-outside pixel. `key` names the contents of the kinds and weights: a cache hit needs
// the same non-zero key. The weights are rounded to fp16 as they are packed, as apply_gauge() rounds them.
struct LaplaceDeviceProblem {
    int width = 0, height = 0, channels = 0;
    const gpu::Buffer* kinds = nullptr;      // PixelKind bytes, 4 per 32-bit word
    const gpu::GpuImage* weights = nullptr;  // 2 channels: right and down edge weights
    const gpu::GpuImage* values = nullptr;   // `channels` channels: the Dirichlet values
    int x0 = 0, y0 = 0, box_width = 0, box_height = 0;
    std::uint64_t key = 0;
};
// Solves it into io.solution as the entry above does (io.weights is not used; a device initial guess
// gives the anchors nothing: the builder set their values). The device counts no pixels for the host:
// the report's free_pixels and gauge_components are -1.
LaplaceReport solve_laplace_gpu(const LaplaceDeviceProblem& problem, const LaplaceParams& params, gpu::Recorder& rec,
                                const LaplaceDeviceIo& io, std::vector<gpu::PassTime>* pass_times = nullptr);

// ---- shared by both backends and the tests ----

// The problem with the weights rounded to fp16 and the gauge applied: anchors turned Dirichlet (value =
// initial or 0), rhs projected, isolated free pixels (no edges) become anchors of their own.
struct GaugedProblem {
    LaplaceProblem problem;
    int gauge_components = 0;
    int free_pixels = 0;
};
GaugedProblem apply_gauge(const LaplaceProblem& problem, const ImageF* initial);

// Per-channel ||c - A f||_2 / ||c||_2 in fp64 for a gauged problem (see above); f holds every pixel.
std::vector<double> relative_residuals(const LaplaceProblem& gauged, const ImageF& solution);

}  // namespace celkit::ops
