// The GPU Laplace solver's work on one problem (laplace_gpu.cpp holds the entries): the level-0 box,
// the cache's level 0 and hierarchy, and GpuSolve, which records the setup, the conjugate gradients
// around the multigrid V-cycle (laplace_multigrid.hpp) and the iterative refinement, submitting with
// Recorder::flush() whenever it reads its convergence scalars back.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/laplace.hpp"
#include "laplace_multigrid.hpp"

namespace celkit::ops {

// The level-0 box inside the problem's images.
struct Box {
    int x0 = 0, y0 = 0, width = 0, height = 0;
};

// Where level 0 comes from: a gauged, full-frame host problem (uploaded by the setup), or a problem
// built on the device.
struct Level0Source {
    int width = 0, height = 0, channels = 0;  // the full frame
    const LaplaceProblem* host = nullptr;     // or null: `kinds` and `values` hold the problem
    const gpu::Buffer* kinds = nullptr;       // device: PixelKind bytes, 4 per word, gauged
    const gpu::Buffer* weights = nullptr;     // right, down planes (replaces host->weights when set)
    const gpu::Buffer* values = nullptr;      // device: the Dirichlet values, `channels` planes
    std::uint64_t key = 0;                    // names the device inputs' operator (0: never cached)
    bool has_rhs() const { return host && !host->rhs.empty(); }
};

struct LaplaceGpuCache::Impl {
    std::uint64_t key = 0;
    bool valid = false;  // coef and the hierarchy hold the operator `key`
    int setups = 0;
    laplace::Grid grid;
    int channels = 0;
    bool mixed = false;
    LaplaceMethod method = LaplaceMethod::multigrid;
    std::unique_ptr<laplace::Multigrid> mg;
    gpu::Buffer coef, x, g, r, r2, z_pre, z, p, p2, e, x64, state, partials, dummy;
    gpu::Buffer args;               // the iterations' indirect dispatch commands: live ones, then their templates
    int shapes = 0;                 // commands in each half
    int last_iterations = 5;        // of the last solve (sizes the first chunk of the next)
    std::uint32_t groups0 = 0;      // workgroups of the level-0 quad kernels (the true residual)
    std::uint32_t pipe_groups = 0;  // workgroups of the pipe kernels (the conjugate gradients)
};

class GpuSolve {
public:
    // The level is `box` of the source's frame; a device initial guess may replace params.initial.
    GpuSolve(gpu::Recorder& rec, const Level0Source& source, const LaplaceParams& params, Box box,
             const gpu::GpuImage* initial, LaplaceGpuCache& cache, std::vector<gpu::PassTime>* times);
    ~GpuSolve();
    // Solves; the solution is left in the cache's level-0 vector x (box layout, Dirichlet values in place).
    LaplaceReport run();
    // fp32 multigrid: records the whole solve for the caller's submit, which completes *out (run()
    // otherwise). Returns false (nothing recorded) where the solve needs the host between its steps.
    bool run_deferred(LaplaceReport* out);
    // Only the packed level (its Dirichlet values), for a problem without free pixels.
    void record_dirichlet_only();
    // Records the solution's copy into a full-frame device image (free and Dirichlet pixels).
    void record_unpad(const gpu::GpuImage& solution);
    // The solution read back, without the row padding (host mode: the box is the whole problem).
    ImageF download();

private:
    class Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace celkit::ops
