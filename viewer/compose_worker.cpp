// The composition mode's worker thread (compose_worker.hpp).
#include "compose_worker.hpp"

#include <algorithm>
#include <span>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/segment/select.hpp"
#include "compose_editor.hpp"

namespace celkit::viewer {

ComposeWorker::ComposeWorker(const segment::SegmentParams& segment_params, const compose::ComposeParams& params,
                             const ops::Exec& exec)
    : composer_(segment_params, params, exec)
{
    thread_ = std::thread([this] { run(); });
}

ComposeWorker::~ComposeWorker()
{
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void ComposeWorker::set_on_ready(std::function<void()> on_ready)
{
    std::lock_guard lock(mutex_);
    on_ready_ = std::move(on_ready);
}

void ComposeWorker::post(ComposeRequest request)
{
    {
        std::lock_guard lock(mutex_);
        pending_ = std::move(request);
    }
    wake_.notify_all();
}

ComposeView ComposeWorker::view() const
{
    std::lock_guard lock(mutex_);
    return view_;
}

void ComposeWorker::publish(const std::function<void(ComposeView&)>& change)
{
    std::function<void()> ready;
    {
        std::lock_guard lock(mutex_);
        change(view_);
        ready = on_ready_;
    }
    if (ready) ready();
}

bool ComposeWorker::superseded(std::uint64_t version) const
{
    std::lock_guard lock(mutex_);
    return stop_ || (pending_ && pending_->version != version);
}

std::shared_ptr<const SourcePane> ComposeWorker::make_pane(const std::filesystem::path& path,
                                                           std::shared_ptr<const compose::Composer::Source> source,
                                                           const segment::Segmentation& seg, std::vector<int> regions,
                                                           std::shared_ptr<const compose::Composer::Extracted> extracted,
                                                           bool complete) const
{
    auto pane = std::make_shared<SourcePane>();
    pane->path = path;
    const ImageF& in = source->image;
    const int w = in.width(), h = in.height(), c = in.channels();
    const int ss = seg.supersample;
    std::vector<std::uint8_t> selected(seg.regions.size() + 1, 0);
    for (const int id : regions) selected[static_cast<std::size_t>(id)] = 1;
    pane->image = ImageF(w, h, 3);
    constexpr float kSelected[3] = {0.25f, 0.55f, 1.0f}, kOutline[3] = {1.0f, 0.5f, 0.0f};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float alpha = (c == 2 || c == 4) ? std::clamp(in.at(x, y, c - 1), 0.0f, 1.0f) : 1.0f;
            float rgb[3];
            for (int k = 0; k < 3; ++k) rgb[k] = in.at(x, y, c >= 3 ? k : 0) * alpha + (1.0f - alpha);
            const int id = seg.labels.at(x, y);
            if (id > 0 && seg.regions[static_cast<std::size_t>(id - 1)].region_class == segment::RegionClass::background)
                for (float& v : rgb) v = 0.55f * v + 0.45f * 0.8f;  // the class decision: background, dimmed
            if (id > 0 && selected[static_cast<std::size_t>(id)] && !extracted)
                for (int k = 0; k < 3; ++k) rgb[k] = 0.4f * rgb[k] + 0.6f * kSelected[k];
            if (extracted) {
                int in_fragment = 0, outline = 0;
                for (int dy = 0; dy < ss; ++dy)
                    for (int dx = 0; dx < ss; ++dx) {
                        const int X = x * ss + dx, Y = y * ss + dy;
                        if (!extracted->fragment.dense_mask.at(X, Y)) continue;
                        ++in_fragment;
                        outline += seg.dense_labels.at(X, Y) == 0;
                    }
                const float share = static_cast<float>(in_fragment) / static_cast<float>(ss * ss);
                const float line = static_cast<float>(outline) / static_cast<float>(ss * ss);
                const float* tint = line * 2.0f >= share ? kOutline : kSelected;
                const float t = 0.6f * share;
                for (int k = 0; k < 3; ++k) rgb[k] = (1.0f - t) * rgb[k] + t * tint[k];
            }
            for (int k = 0; k < 3; ++k) pane->image.at(x, y, k) = rgb[k];
        }
    pane->source = std::move(source);
    pane->regions = std::move(regions);
    pane->extracted = std::move(extracted);
    pane->complete = complete;
    return pane;
}

void ComposeWorker::run()
{
    for (;;) {
        ComposeRequest r;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
            if (stop_) return;
            r = std::move(*pending_);
            pending_.reset();
        }
        const auto stage = [&](std::string_view s) {
            const std::string text(s);
            publish([&](ComposeView& v) { v.stage = text; });
        };
        std::string error;
        try {
            // 1. The source pane's cartoon.
            std::shared_ptr<const compose::Composer::Source> source;
            if (!r.source.empty()) {
                try {
                    if (!composer_.has_source(r.source)) stage("reading " + r.source.filename().string());
                    source = composer_.source(r.source, stage);
                } catch (const IoError& e) {
                    error = e.what();
                } catch (const InvalidArgument& e) {
                    error = e.what();
                }
            }
            if (superseded(r.version)) continue;
            // 2. The draft's selection: its regions at once, then its extraction.
            std::shared_ptr<const compose::Composer::Extracted> extracted;
            const bool selects = r.draft && has_selection(*r.draft);
            const auto show = [&](std::shared_ptr<const SourcePane> pane) {
                publish([&](ComposeView& v) {
                    v.pane = std::move(pane);
                    v.source_version = r.version;
                });
            };
            if (source && selects && r.draft->source == r.source) {
                try {
                    if (r.draft->select.cuts.empty())  // cut regions exist only once the cuts are applied
                        show(make_pane(r.source, source, source->seg, segment::select_regions(source->seg, r.draft->select),
                                       nullptr, false));
                    stage("extracting the selection");
                    extracted = composer_.extract(*r.draft);
                } catch (const InvalidArgument& e) {
                    error = e.what();
                }
            }
            // The same source and extraction as the last complete pane (a moved scribble): that pane again.
            if (!source) {
                last_pane_ = nullptr;
            } else if (!last_pane_ || last_pane_->source != source || last_pane_->extracted != extracted ||
                       (!extracted && !last_pane_->regions.empty())) {
                last_pane_ = extracted ? make_pane(r.source, source, extracted->segmentation(), extracted->regions, extracted, true)
                                       : make_pane(r.source, source, source->seg, {}, nullptr, true);
            }
            show(last_pane_);
            if (superseded(r.version)) continue;
            // 3. The canvas.
            compose::Composition c = r.composition;
            const bool with_draft = r.draft_placeable && extracted;
            if (with_draft) c.fragments.push_back(*r.draft);
            std::shared_ptr<compose::ComposeResult> canvas;
            stage("composing");
            // A bad input (a selection, a placement, a missing source) is the request's error, not the worker's.
            const auto attempt = [&](const std::function<void()>& step) {
                try {
                    step();
                    return true;
                } catch (const InvalidArgument& e) {
                    error = e.what();
                } catch (const IoError& e) {
                    error = e.what();
                }
                return false;
            };
            const auto compose_canvas = [&] { canvas = std::make_shared<compose::ComposeResult>(composer_.render(c, false, stage)); };
            if (!attempt(compose_canvas) && with_draft) {
                c.fragments.pop_back();
                attempt(compose_canvas);
            } else if (with_draft) {
                c.fragments.pop_back();  // the SVG export holds what was added only
            }
            std::string exported;
            if (!r.export_svg.empty()) {
                stage("writing " + r.export_svg.filename().string());
                attempt([&] {
                    if (c.fragments.empty()) throw InvalidArgument("nothing to export: add a fragment first");
                    const compose::ComposeResult vectors = composer_.render(c, true, stage);
                    io::write_file_atomic(r.export_svg, std::as_bytes(std::span(vectors.svg.data(), vectors.svg.size())));
                    exported = r.export_svg.string() + ": " + std::to_string(c.fragments.size()) + " fragment(s) as vectors";
                });
            }
            publish([&](ComposeView& v) {
                if (canvas) v.canvas = canvas;
                v.canvas_version = v.done_version = r.version;
                v.error = error;
                v.stage.clear();
                if (!exported.empty()) v.exported = exported;
            });
        } catch (const std::exception& e) {
            const std::string what = e.what();
            publish([&](ComposeView& v) {
                v.fatal = what;
                v.stage.clear();
            });
            return;
        }
    }
}

}  // namespace celkit::viewer
