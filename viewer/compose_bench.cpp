// The composition mode's benchmark (compose_bench.hpp).
#include "compose_bench.hpp"

#include <algorithm>
#include <cstdio>

namespace celkit::viewer {

namespace {

double median(std::vector<double> v)
{
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

ComposeBench::ComposeBench(const compose::Composition& c) : others_(c)
{
    const auto warped = std::find_if(c.fragments.begin(), c.fragments.end(),
                                     [](const compose::FragmentSpec& f) { return f.mode != compose::Mode::rigid; });
    const std::size_t k = warped == c.fragments.end() ? 0 : static_cast<std::size_t>(warped - c.fragments.begin());
    template_ = c.fragments[k];
    others_.fragments.erase(others_.fragments.begin() + static_cast<std::ptrdiff_t>(k));
}

bool ComposeBench::step(ComposeEditor& ed, bool settled, std::uint64_t request)
{
    if (waiting_ || !settled) return false;
    const auto edit = [&](const std::function<void(ComposeDoc&)>& change) {
        ed.edit(change);
        expect_ = request + 1;  // the post after this step
        edited_ = Clock::now();
        waiting_ = true;
    };
    if (phase_ == 0) {  // the source, and the composition without the fragment
        if (step_++ > 0) {
            phase_ = 1, step_ = 0;
        } else {
            edit([&](ComposeDoc& d) {
                d.composition = others_;
                d.draft = {};
                d.draft.source = template_.source;
                d.draft.source_name = template_.source_name;
                d.draft.mode = template_.mode;
            });
            return false;
        }
    }
    if (phase_ == 1) {
        if (step_ == kSelections) {
            phase_ = 2, step_ = 0;
        } else {
            const float shift = 1e-3f * static_cast<float>(++step_);
            edit([&](ComposeDoc& d) {
                d.draft.select = template_.select;
                for (auto& p : d.draft.select.points) p[0] += shift;
                for (auto& p : d.draft.select.curve) p[0] += shift;
                for (auto& s : d.draft.select.scribbles)
                    for (auto& p : s) p[0] += shift;
            });
            return false;
        }
    }
    if (phase_ == 2) {
        if (step_ > kMoves) return true;
        const float shift = static_cast<float>(step_++);
        edit([&](ComposeDoc& d) {
            d.draft.mode = template_.mode;
            d.draft.scribble_source = template_.scribble_source;
            d.draft.scribble_target = template_.scribble_target;
            d.draft.transform = template_.transform;
            for (auto& p : d.draft.scribble_target) p[0] += shift;
            d.draft.transform.translate[0] += shift;
        });
    }
    return false;
}

void ComposeBench::drawn(std::uint64_t drawn_pane, std::uint64_t drawn_outline, std::uint64_t drawn_canvas)
{
    if (!waiting_) return;
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - edited_).count();
    constexpr int kUntimed = 4;
    if (phase_ == 1 && drawn_pane >= expect_ && !highlighted_) {
        highlighted_ = true;
        if (step_ > kUntimed) highlight_ms_.push_back(ms);
    }
    if (phase_ == 0 && drawn_outline >= expect_ && drawn_canvas >= expect_) {
        segmentation_ms_ = ms;
    } else if (phase_ == 1 && drawn_outline >= expect_ && drawn_canvas >= expect_) {
        if (step_ > kUntimed) outline_ms_.push_back(ms);
        highlighted_ = false;
    } else if (phase_ == 2 && drawn_canvas >= expect_) {
        if (step_ > 1) canvas_ms_.push_back(ms);  // the first move also places the fragment anew
    } else {
        return;
    }
    waiting_ = false;
}

void ComposeBench::report(const gpu::Context& context, const compose::Composition& c, int cw, int ch) const
{
    std::printf("celkit-viewer --composition --bench on %s (canvas %dx%d, %zu other fragment(s), draft %s from %s), medians\n",
                context.caps().name.c_str(), cw, ch, c.fragments.size(),
                template_.mode == compose::Mode::rigid ? "rigid" : template_.mode == compose::Mode::warp ? "warp" : "uniform",
                template_.source.filename().string().c_str());
    std::printf("  the other fragments composed (the source held): %.0f ms\n", segmentation_ms_);
    std::printf("  selection changed -> selected regions on screen: %.0f ms (max %.0f, %zu selections)\n",
                median(highlight_ms_), max_of(highlight_ms_), highlight_ms_.size());
    std::printf("  selection changed -> extracted outline on screen: %.0f ms (max %.0f)\n", median(outline_ms_),
                max_of(outline_ms_));
    std::printf("  %s changed -> composed canvas on screen: %.0f ms (max %.0f, %zu moves)\n",
                template_.mode == compose::Mode::rigid ? "transform" : "target scribble", median(canvas_ms_),
                max_of(canvas_ms_), canvas_ms_.size());
    std::fflush(stdout);
}

}  // namespace celkit::viewer
