// The viewer's background frames (frame_worker.hpp).
#include "frame_worker.hpp"

#include <chrono>
#include <cstdlib>

#include "celkit/core/image_io.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/pack_rgba8.hpp"

namespace celkit::viewer {

FrameWorker::FrameWorker(Scene scene, render::SceneAssets assets, gpu::Context& context, const ops::Exec& chain_exec)
    : scene_(std::move(scene)), context_(context), chain_exec_(chain_exec)
{
    const io::LoadedImage first = io::read_image(scene_.frames.front());
    width_ = first.pixels.width();
    height_ = first.pixels.height();
    settings_ = render::RenderSettings::of(scene_);
    renderer_ = std::make_unique<render::FrameRenderer>(scene_.labels, std::move(assets), ops::Exec::gpu(context_));
    renderer_->set_read_back(false);
    states_.resize(scene_.frames.size());
    frames_.resize(scene_.frames.size());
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

std::shared_ptr<const Frame> FrameWorker::frame(int index) const
{
    std::lock_guard lock(mutex_);
    if (index < 1 || index > frame_count()) return nullptr;
    return frames_[static_cast<std::size_t>(index - 1)];
}

FrameWorker::Status FrameWorker::status() const
{
    std::lock_guard lock(mutex_);
    return status_;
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
    const int n = frame_count();
    for (int d = 0; d < n; ++d)
        for (int k : {playhead_ + d, playhead_ - d})
            if (k >= 1 && k <= n && !frames_[static_cast<std::size_t>(k - 1)]) return k;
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
    }
}

void FrameWorker::compute(int index)
{
    using Clock = std::chrono::steady_clock;
    // The chain runs in order: every state before `index` first (each one a unit of work, so a moved
    // playhead is seen between frames).
    int first_missing = 1;
    while (first_missing <= index && states_[static_cast<std::size_t>(first_missing - 1)]) ++first_missing;
    double chain_ms = 0.0;
    for (int k = first_missing; k <= index; ++k) {
        const auto t0 = Clock::now();
        set_stage(k, k == 1 ? "paint" : "registration");
        const ImageF grey = io::to_luminance(io::read_image(scene_.frames[static_cast<std::size_t>(k - 1)]).pixels);
        states_[static_cast<std::size_t>(k - 1)] =
            k == 1 ? track::first_frame(scene_, grey, params_, chain_exec_)
                   : track::next_frame(scene_, *states_[static_cast<std::size_t>(k - 2)], grey, params_, chain_exec_);
        chain_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        {
            std::lock_guard lock(mutex_);
            if (stop_) return;
            // A frame nearer the playhead than `index` now? Stop here; the next round picks it.
            if (k < index && next_target() != index) return;
        }
    }
    const track::FrameState& state = *states_[static_cast<std::size_t>(index - 1)];
    const ImageF lineart = render::lineart_of(io::read_image(scene_.frames[static_cast<std::size_t>(index - 1)]).pixels);
    auto frame = std::make_shared<Frame>();
    frame->index = index;
    frame->chain_ms = chain_ms;
    renderer_->render(index, lineart, state.labels, state.depth, settings_, &frame->stats,
                      [&](std::string_view stage) { set_stage(index, std::string(stage).c_str()); }, &state.coords);
    frame->image = gpu::Image2D(context_, static_cast<std::uint32_t>(width_), static_cast<std::uint32_t>(height_),
                                VK_FORMAT_R8G8B8A8_UNORM);
    gpu::Recorder rec(context_);
    ops::pack_rgba8_gpu(rec, *renderer_->gpu_passes().color, frame->image);
    rec.submit();
    std::lock_guard lock(mutex_);
    frames_[static_cast<std::size_t>(index - 1)] = std::move(frame);
    ++status_.ready;
    status_.computing = 0;
    status_.stage.clear();
}

}  // namespace celkit::viewer
