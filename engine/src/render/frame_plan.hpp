// FrameRenderer's internals shared by its files (frame.cpp, frame_cpu.cpp, frame_gpu.cpp): the reuse
// plan (what a render can take from the last one, decided once), the inputs every stage reads, and the
// stage clock behind FrameStats.
#pragma once

#include <chrono>
#include <functional>
#include <string_view>
#include <vector>

#include "celkit/render/composite.hpp"
#include "celkit/render/depth.hpp"
#include "celkit/render/frame.hpp"

namespace celkit::render {

// What this render shares with the last one. Resident state the GPU keeps (which passes the device
// still holds) refines it in frame_gpu.cpp.
struct FrameRenderer::Plan {
    bool same_frame = false;    // same frame key and size: warm starts from the last solutions
    bool same_surface = false;  // and the same labels, depth constraints and coordinates: the normals stand
    float strength = 0.0f;      // the rounding strength of this render (0 with the layer off)
    bool same_strength = false;
    bool reuse_rounding() const { return same_surface && same_strength; }
};

struct FrameRenderer::Inputs {
    int frame_key = 0;
    int width = 0, height = 0;
    ImageF ink;  // the line art (grey or RGB)
    const ImageI32& labels;
    const ImageF* coords;  // the carried texture coordinates, or null (frame 1)
    DepthLayers layers;
    ops::LaplaceProblem gradient;  // the gradient stops' problem (0x0 without stops)
    ops::LaplaceParams params, gradient_params;
    std::vector<LabelStyle> styles;
    CompositeParams composite;
};

// Per-stage wall and GPU times. On the GPU a stage's time includes the passes recorded before it that
// ran in its submits.
class FrameRenderer::Stages {
public:
    using Clock = std::chrono::steady_clock;
    Stages(FrameStats& stats, const ops::Exec& exec, const std::function<void(std::string_view)>& progress)
        : stats_(stats), exec_(exec), progress_(progress)
    {
    }
    // The exec to run a stage's work on: it collects the stage's GPU pass times.
    ops::Exec exec()
    {
        ops::Exec e = exec_;
        e.pass_times = &times_;
        return e;
    }
    std::vector<gpu::PassTime>* times() { return &times_; }
    // `recorded`: on the GPU, the passes recorded so far in the frame's recording
    // (Recorder::passes_recorded()), so attribute() can give the stage its passes' GPU time.
    void start(const char* name, std::size_t recorded = kNone)
    {
        if (progress_) progress_(name);
        t0_ = Clock::now();
        first_ = recorded;
    }
    void finish(const char* name, std::size_t recorded = kNone);
    // A frame recorded into one submit returns every pass's time only at its end: each stage started
    // and finished with pass counts gets the GPU time of its own passes from `one_submit`.
    void attribute(const std::vector<gpu::PassTime>& one_submit);
    FrameStats& stats() { return stats_; }

private:
    FrameStats& stats_;
    const ops::Exec& exec_;
    const std::function<void(std::string_view)>& progress_;
    static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
    struct Mark {
        std::size_t stage, first, last;  // stats_.stages index; passes [first, last) of the recording
    };
    std::vector<gpu::PassTime> times_;
    std::vector<Mark> marks_;
    std::size_t first_ = kNone;
    Clock::time_point t0_;
};

}  // namespace celkit::render
