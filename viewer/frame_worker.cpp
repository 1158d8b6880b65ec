// The viewer's background frames (frame_worker.hpp).
#include "frame_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include "celkit/core/image_io.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/pack_rgba8.hpp"

namespace celkit::viewer {

FrameWorker::FrameWorker(Scene scene, render::SceneAssets assets, gpu::Context& context, const ops::Exec& chain_exec,
                         bool host_solves)
    : scene_(std::make_shared<const Scene>(std::move(scene))), context_(context),
      chain_(*scene_, track::SequenceParams{}, chain_exec)
{
    const Scene& s = *scene_;
    const io::LoadedImage first = io::read_image(s.frames.front());
    width_ = first.pixels.width();
    height_ = first.pixels.height();
    frame_count_ = static_cast<int>(s.frames.size());
    look_.settings = render::RenderSettings::of(s);
    interactive_ = std::make_unique<render::FrameRenderer>(s.labels, assets, ops::Exec::gpu(context_));
    background_ = std::make_unique<render::FrameRenderer>(s.labels, std::move(assets), ops::Exec::gpu(context_));
    interactive_->set_read_back(false);
    background_->set_read_back(false);
    interactive_->set_host_solves(host_solves);
    background_->set_host_solves(host_solves);
    const std::size_t n = s.frames.size();
    frames_.resize(n);
    epochs_.assign(n, 0);
    scribbles_.resize(n);
    depth_.resize(n);
    thread_ = std::thread([this] { run(); });
}

FrameWorker::~FrameWorker()
{
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void FrameWorker::set_playhead(int frame)
{
    {
        std::lock_guard lock(mutex_);
        playhead_ = std::clamp(frame, 1, frame_count());
    }
    wake_.notify_all();
}

void FrameWorker::set_look(const Look& look)
{
    {
        std::lock_guard lock(mutex_);
        if (look == look_) return;
        look_ = look;
        ++version_;
    }
    wake_.notify_all();
}

Look FrameWorker::look() const
{
    std::lock_guard lock(mutex_);
    return look_;
}

bool FrameWorker::current(const Frame& frame) const
{
    std::lock_guard lock(mutex_);
    return frame.version == version_ && frame.epoch == epochs_[static_cast<std::size_t>(frame.index - 1)];
}

bool FrameWorker::wanted(int index) const
{
    const std::shared_ptr<const Frame>& f = frames_[static_cast<std::size_t>(index - 1)];
    return !f || f->version != version_ || f->epoch != epochs_[static_cast<std::size_t>(index - 1)];
}

void FrameWorker::edit(const Scene& scene, int from)
{
    {
        std::lock_guard lock(mutex_);
        scene_ = std::make_shared<const Scene>(scene);
        ++scene_version_;
        from = std::clamp(from, 1, frame_count_);
        invalidate_from_ = invalidate_from_ == 0 ? from : std::min(invalidate_from_, from);
        for (int k = from; k <= frame_count_; ++k) ++epochs_[static_cast<std::size_t>(k - 1)];
        status_.error.clear();  // an edit may fix what failed
    }
    wake_.notify_all();
}

std::vector<Scribble> FrameWorker::scribbles(int index) const
{
    std::lock_guard lock(mutex_);
    return index >= 1 && index <= frame_count_ ? scribbles_[static_cast<std::size_t>(index - 1)] : std::vector<Scribble>{};
}

std::vector<DepthConstraint> FrameWorker::depth(int index) const
{
    std::lock_guard lock(mutex_);
    return index >= 1 && index <= frame_count_ ? depth_[static_cast<std::size_t>(index - 1)] : std::vector<DepthConstraint>{};
}

void FrameWorker::set_prefetch(bool prefetch)
{
    {
        std::lock_guard lock(mutex_);
        prefetch_ = prefetch;
    }
    wake_.notify_all();
}

std::shared_ptr<const Frame> FrameWorker::frame(int index) const
{
    std::lock_guard lock(mutex_);
    if (index < 1 || index > frame_count()) return nullptr;
    return frames_[static_cast<std::size_t>(index - 1)];
}

FrameWorker::Status FrameWorker::status() const
{
    std::lock_guard lock(mutex_);
    Status s = status_;
    for (const std::shared_ptr<const Frame>& f : frames_) s.ready += f && f->version == version_;
    return s;
}

void FrameWorker::set_stage(int index, const char* stage)
{
    std::lock_guard lock(mutex_);
    status_.computing = index;
    status_.stage = stage;
}

// Nearest to the playhead; at equal distance the later frame (playback runs forward). Caller holds mutex_.
int FrameWorker::next_target() const
{
    if (!prefetch_) return wanted(playhead_) ? playhead_ : 0;
    const int n = frame_count();
    for (int d = 0; d < n; ++d)
        for (int k : {playhead_ + d, playhead_ - d})
            if (k >= 1 && k <= n && wanted(k)) return k;
    return 0;
}

void FrameWorker::run()
{
    for (;;) {
        int target = 0;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || (status_.error.empty() && next_target() != 0); });
            if (stop_) return;
            target = next_target();
        }
        try {
            compute(target);
        } catch (const std::exception& e) {
            std::lock_guard lock(mutex_);
            status_.error = "frame " + std::to_string(target) + ": " + e.what();
            status_.computing = 0;
        }
        std::function<void()> notify;
        {
            std::lock_guard lock(mutex_);
            notify = on_ready_;
        }
        if (notify) notify();
    }
}

void FrameWorker::compute(int index)
{
    std::shared_ptr<const Scene> scene_ptr;
    std::uint64_t scene_version = 0;
    int invalidate_from = 0;
    {
        std::lock_guard lock(mutex_);
        invalidate_from = invalidate_from_;
        invalidate_from_ = 0;
        scene_ptr = scene_;
        scene_version = scene_version_;
    }
    const Scene& scene = *scene_ptr;  // this round's snapshot
    if (invalidate_from != 0) chain_.edit(scene, invalidate_from);
    auto edited = [&] {  // an edit since the snapshot: this round's results are stale
        std::lock_guard lock(mutex_);
        return scene_version != scene_version_;
    };
    // The chain runs in order: every state before `index` first (each one a unit of work, so a moved
    // playhead is seen between frames).
    double chain_ms = 0.0;
    for (int k = chain_.first_missing(index); k <= index; ++k) {
        const track::FrameState& computed =
            chain_.state(k, nullptr, [&](std::string_view stage) { set_stage(k, std::string(stage).c_str()); });
        chain_ms = chain_.times(k).total_ms;
        if (edited()) return;
        {
            std::lock_guard lock(mutex_);
            scribbles_[static_cast<std::size_t>(k - 1)] = computed.scribbles;
            depth_[static_cast<std::size_t>(k - 1)] = computed.depth;
            if (stop_) return;
            // A frame nearer the playhead than `index` now? Stop here; the next round picks it.
            if (k < index && next_target() != index) return;
        }
    }
    const track::FrameState& state = chain_.state(index);
    const ImageF lineart = render::lineart_of(io::read_image(scene.frames[static_cast<std::size_t>(index - 1)]));
    auto frame = std::make_shared<Frame>();
    frame->index = index;
    frame->chain_ms = chain_ms;
    Look look;
    bool playhead = false;
    {
        std::lock_guard lock(mutex_);
        look = look_;
        frame->version = version_;
        frame->epoch = epochs_[static_cast<std::size_t>(index - 1)];
        playhead = index == playhead_;
    }
    render::FrameRenderer& renderer = playhead ? *interactive_ : *background_;
    const render::FramePasses passes =
        renderer.render(index, lineart, state.labels, state.depth, look.settings, &frame->stats,
                        [&](std::string_view stage) { set_stage(index, std::string(stage).c_str()); }, &state.coords);
    frame->image = gpu::Image2D(context_, static_cast<std::uint32_t>(width_), static_cast<std::uint32_t>(height_),
                                VK_FORMAT_R8G8B8A8_UNORM);
    const render::GpuFramePasses g = renderer.gpu_passes();
    gpu::Recorder rec(context_);
    switch (look.pass) {
        case Pass::frame: ops::pack_rgba8_gpu(rec, *g.color, frame->image, {1.0f, 0.0f, true}); break;
        case Pass::labels: ops::pack_labels_rgba8_gpu(rec, *g.labels, width_, height_, frame->image); break;
        case Pass::depth: {
            const float top = *std::max_element(passes.depth.data().begin(), passes.depth.data().end());
            ops::pack_rgba8_gpu(rec, *g.depth, frame->image, {1.0f / std::max(1.0f, top), 0.0f});
            break;
        }
        case Pass::normals: ops::pack_rgba8_gpu(rec, *g.normals, frame->image, {0.5f, 0.5f}); break;
        case Pass::uv:
            ops::pack_rgba8_gpu(rec, *g.uv, frame->image, {1.0f / static_cast<float>(std::max(width_, height_)), 0.0f});
            break;
        case Pass::shading: ops::pack_rgba8_gpu(rec, *g.shading, frame->image); break;
        case Pass::ao: ops::pack_rgba8_gpu(rec, *g.ao, frame->image); break;
        case Pass::flat: ops::pack_rgba8_gpu(rec, *g.base, frame->image, {1.0f, 0.0f, true}); break;
    }
    rec.submit();
    if (edited()) return;
    std::lock_guard lock(mutex_);
    std::shared_ptr<const Frame>& slot = frames_[static_cast<std::size_t>(index - 1)];
    slot = std::move(frame);
    status_.computing = 0;
    status_.stage.clear();
}

void FrameWorker::set_on_ready(std::function<void()> on_ready)
{
    std::lock_guard lock(mutex_);
    on_ready_ = std::move(on_ready);
}

}  // namespace celkit::viewer
