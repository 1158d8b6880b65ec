// celkit-viewer --bench: the interactive loop measured in the window (app.cpp drives it).
#pragma once

#include <vulkan/vulkan.h>

#include <chrono>
#include <vector>

#include "celkit/gpu/context.hpp"
#include "celkit/render/frame.hpp"
#include "frame_worker.hpp"

namespace celkit::viewer {

// `--bench`: the interactive loop measured in the window. Prefetch off, so each scrubbed-to frame is
// one nobody computed yet: the time from moving the playhead to the frame on the screen (chain step +
// render + present); then the light dragged in steps on the last of them: the time from a light change
// to its frame on the screen (re-shade + present), and the UI loop's time per drawn frame meanwhile.
struct Bench {
    static constexpr int kScrub = 5, kLightSteps = 40;
    int phase = 0;  // 0 first frame, 1 scrubbing, 2 light steps, 3 done
    int step = 0;
    using Clock = std::chrono::steady_clock;
    Clock::time_point started = Clock::now(), t0 = Clock::now(), last_draw = Clock::now();
    double first_ms = 0.0;
    std::vector<double> scrub_ms, light_ms, loop_ms;
    std::vector<double> scrub_chain_ms;   // the chain step of each scrubbed-to frame
    render::FrameStats last_stats;
    render::FrameStats scrub_stats;       // the render of the last scrubbed-to frame
};

// Advances the benchmark after a drawn frame that shows `current` with the current look.
void bench_step(Bench& b, bool shown_current, int& target, Look& look, int n, const Frame* frame);
void bench_report(const Bench& b, const gpu::Context& context, int fw, int fh, VkExtent2D window);

}  // namespace celkit::viewer
