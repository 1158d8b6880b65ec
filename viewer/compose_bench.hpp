// celkit-viewer --composition FILE --bench: the sketch interface's latencies measured in the window
// (compose_bench.cpp; compose_app.cpp drives it). The composition's first warped fragment (else its
// first) is made again as the draft, over the others: its source segmented (once, untimed beyond a
// line), its selection drawn kSelections times (each a new selection: the points moved by 1/1000 px, so
// each is extracted anew) timed from the edit to the selected regions on the screen and to their
// extracted outline on the screen (the first 4 selections untimed: the Composer's memory for
// extractions reaching its steady state), then its target scribble
// (or, rigid, its translation) moved kMoves times by a pixel, timed from the edit to the composed
// canvas on the screen.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "celkit/compose/composition.hpp"
#include "celkit/gpu/context.hpp"
#include "compose_editor.hpp"

namespace celkit::viewer {

class ComposeBench {
public:
    static constexpr int kSelections = 10, kMoves = 10;
    explicit ComposeBench(const compose::Composition& c);
    // Before the frame's post: the next edit once the last one is on the screen (`settled`); true when done.
    bool step(ComposeEditor& ed, bool settled, std::uint64_t request);
    // After a drawn frame: what it shows.
    void drawn(std::uint64_t drawn_pane, std::uint64_t drawn_outline, std::uint64_t drawn_canvas);
    void report(const gpu::Context& context, const compose::Composition& c, int cw, int ch) const;

private:
    using Clock = std::chrono::steady_clock;
    compose::FragmentSpec template_;
    compose::Composition others_;
    int phase_ = 0, step_ = 0;
    std::uint64_t expect_ = 0;   // the request the last edit becomes
    bool waiting_ = false;
    Clock::time_point edited_ = Clock::now(), started_ = Clock::now();
    double segmentation_ms_ = 0.0;
    std::vector<double> highlight_ms_, outline_ms_, canvas_ms_;
    bool highlighted_ = false;  // of the current selection step
};

}  // namespace celkit::viewer
