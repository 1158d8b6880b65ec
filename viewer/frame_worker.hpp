// The viewer's frames, computed on a worker thread so the UI never waits: the animation chain
// (track/sequence.hpp: paint frame 1, then registration, transfer and repaint frame by frame, on
// `chain_exec`) and the render of each frame on the GPU (render/frame.hpp, no read-back), packed into a
// resident RGBA8 image that the UI blits to the screen. Frames nearest the playhead go first (ahead
// before behind); rendered frames stay cached, so scrubbing over them is instant.
//
// The look (render settings, layers and the pass shown) can change at any time: every cached frame
// becomes stale (still shown, marked as such) and is rendered again, the playhead's frame first. The
// playhead's frame has a renderer of its own, so re-rendering it with a new light or strength reuses
// its resident solves (render/frame.hpp) while the background frames use the other.
//
// The scene itself can be edited (scribbles, depth arrows): the chain is recomputed from the edited
// frame on (its LazyBrush repaint first), earlier frames stay as they are.
#pragma once

#include <cstdint>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "celkit/core/scene.hpp"
#include "celkit/gpu/context.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/track/chain.hpp"

namespace celkit::viewer {

// What the frame image shows: the rendered frame or one of its passes (as `celkit render --passes`
// writes them, for the eye: normals (n + 1) / 2, depth / its largest level, uv / the frame's size).
enum class Pass { frame, labels, depth, normals, uv, shading, ao, flat };
inline constexpr const char* kPassNames[] = {"frame", "labels", "depth", "normals", "uv", "shading", "ao", "flat colours"};

struct Look {
    render::RenderSettings settings;
    Pass pass = Pass::frame;
    bool operator==(const Look&) const = default;
};

struct Frame {
    int index = 0;              // 1-based
    std::uint64_t version = 0;  // of the look it shows
    std::uint64_t epoch = 0;    // of the frame's chain state it shows (edits bump it)
    gpu::Image2D image;         // R8G8B8A8_UNORM, the frame's size, in VK_IMAGE_LAYOUT_GENERAL
    render::FrameStats stats;   // the render's stages
    double chain_ms = 0.0;      // paint or registration + transfer + repaint of this frame
};

class FrameWorker {
public:
    // host_solves: the renderers solve on the host (render::FrameRenderer::set_host_solves).
    FrameWorker(Scene scene, render::SceneAssets assets, gpu::Context& context, const ops::Exec& chain_exec,
                bool host_solves = false);
    ~FrameWorker();  // stops the worker (after its current stage) and joins it
    FrameWorker(const FrameWorker&) = delete;
    FrameWorker& operator=(const FrameWorker&) = delete;

    // Called on the worker thread (no lock held) whenever a frame is published or the worker fails:
    // the UI's wake-up (glfwPostEmptyEvent), so it can sleep while waiting. Set before set_playhead.
    void set_on_ready(std::function<void()> on_ready);

    int frame_count() const { return frame_count_; }
    int width() const { return width_; }
    int height() const { return height_; }
    void set_playhead(int frame);
    // Off: only the playhead's frame is computed (the benchmark's "not cached yet" frames).
    void set_prefetch(bool prefetch);
    void set_look(const Look& look);
    Look look() const;
    // Replaces the scene (same frames and labels, edited scribbles or depth) and recomputes the chain
    // from frame `from` on.
    void edit(const Scene& scene, int from);
    // The scribbles and depth constraints the chain carries on frame `index` (empty before its state).
    std::vector<Scribble> scribbles(int index) const;
    std::vector<DepthConstraint> depth(int index) const;
    // The frame's latest image (maybe of an older look: see current()), or null before its first render.
    // The UI keeps the pointer while the GPU reads it.
    std::shared_ptr<const Frame> frame(int index) const;
    bool current(const Frame& frame) const;

    struct Status {
        int computing = 0;       // the frame being worked on (0: idle)
        std::string stage;       // its current stage
        int ready = 0;           // frames rendered with the current look
        std::string error;       // the first failure (the worker stops then)
    };
    Status status() const;

private:
    void run();
    void compute(int index);     // the chain up to `index`, then its render
    int next_target() const;     // nearest unrendered frame to the playhead, 0 when all are done
    void set_stage(int index, const char* stage);
    bool wanted(int index) const;  // missing or stale; caller holds mutex_

    std::shared_ptr<const Scene> scene_;  // guarded by mutex_; the worker works on a snapshot
    gpu::Context& context_;
    int width_ = 0, height_ = 0, frame_count_ = 0;
    std::unique_ptr<render::FrameRenderer> interactive_, background_;  // worker thread only
    track::Chain chain_;                                                // worker thread only

    mutable std::mutex mutex_;  // guards what follows
    std::condition_variable wake_;
    std::vector<std::shared_ptr<const Frame>> frames_;
    std::vector<std::uint64_t> epochs_;              // per frame: bumped when its chain state is invalidated
    int invalidate_from_ = 0;                        // states from this frame on are to be dropped (0: none)
    std::uint64_t scene_version_ = 0;                // bumped by edit()
    std::vector<std::vector<Scribble>> scribbles_;   // per frame, as carried
    std::vector<std::vector<DepthConstraint>> depth_;
    int playhead_ = 1;
    bool prefetch_ = true;
    Look look_;
    std::uint64_t version_ = 1;
    bool stop_ = false;
    Status status_;
    std::function<void()> on_ready_;
    std::thread thread_;
};

}  // namespace celkit::viewer
