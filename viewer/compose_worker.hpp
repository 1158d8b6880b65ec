// The composition mode's work, on a thread of its own so the UI never waits (compose_app.cpp): one
// compose::Composer for the whole session, so each source is segmented once and each selection
// extracted once; an edit then costs the warps of the canvas alone.
//
// The UI posts the latest state (a Request, numbered); the worker answers it in three steps, each
// published as soon as it is done and dropped for a newer request between steps:
//  1. the source pane's cartoon read and segmented (progress shown),
//  2. the draft fragment's selection drawn as the pane's highlight: its regions at once (the selection
//     alone), then with its extracted outline,
//  3. the canvas: the composition's fragments and the draft (when it can be placed) composed.
// A bad selection or placement is not fatal: the step's message goes into View::error and the canvas is
// composed without the draft.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "celkit/compose/composer.hpp"
#include "celkit/core/image.hpp"

namespace celkit::viewer {

struct ComposeRequest {
    std::uint64_t version = 0;
    compose::Composition composition;            // the fragments added so far (and the canvas)
    std::optional<compose::FragmentSpec> draft;  // the fragment being made: its source and selection
    bool draft_placeable = false;                // it has what its mode needs to go on the canvas
    std::filesystem::path source;                // the source pane's cartoon (empty: none)
    std::filesystem::path export_svg;            // non-empty: also write the SVG of the canvas there
};

// The source pane: the cartoon with the class decisions (background regions dimmed) and the draft's
// selection (selected regions tinted, the extracted outline in orange); RGB as stored in the file.
struct SourcePane {
    std::filesystem::path path;
    ImageF image;
    std::shared_ptr<const compose::Composer::Source> source;
    std::vector<int> regions;                                       // the selected regions shown
    std::shared_ptr<const compose::Composer::Extracted> extracted;  // null: the outline not extracted yet
    bool complete = false;  // the selection's extraction is shown, or there is none to show
};

struct ComposeView {
    std::uint64_t source_version = 0;   // the request the pane answers
    std::uint64_t canvas_version = 0;   // the request the canvas answers
    std::uint64_t done_version = 0;     // the last request answered in full (all three steps)
    std::shared_ptr<const SourcePane> pane;
    std::shared_ptr<const compose::ComposeResult> canvas;
    std::string error;                  // of done_version's request (empty: none)
    std::string stage;                  // what the worker is doing now (empty: idle)
    std::string fatal;                  // the worker failed and stopped
    std::string exported;               // the last SVG written (its message)
};

class ComposeWorker {
public:
    ComposeWorker(const segment::SegmentParams& segment_params, const compose::ComposeParams& params,
                  const ops::Exec& exec);
    ~ComposeWorker();  // stops after the current step and joins
    ComposeWorker(const ComposeWorker&) = delete;
    ComposeWorker& operator=(const ComposeWorker&) = delete;

    // On the worker thread whenever something is published (the UI's wake-up).
    void set_on_ready(std::function<void()> on_ready);
    void post(ComposeRequest request);
    ComposeView view() const;

private:
    void run();
    void publish(const std::function<void(ComposeView&)>& change);
    bool superseded(std::uint64_t version) const;
    // The pane of `source` with `regions` of `seg` tinted and, given `extracted`, its outline.
    std::shared_ptr<const SourcePane> make_pane(const std::filesystem::path& path,
                                                std::shared_ptr<const compose::Composer::Source> source,
                                                const segment::Segmentation& seg, std::vector<int> regions,
                                                std::shared_ptr<const compose::Composer::Extracted> extracted,
                                                bool complete) const;

    compose::Composer composer_;                 // worker thread only
    std::shared_ptr<const SourcePane> last_pane_;  // worker thread only: the last complete pane
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<ComposeRequest> pending_;
    ComposeView view_;
    bool stop_ = false;
    std::function<void()> on_ready_;
    std::thread thread_;
};

}  // namespace celkit::viewer
