// The animation chain (track/sequence.hpp).
#include "celkit/track/sequence.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "celkit/render/depth.hpp"
#include "celkit/ops/texture_sample.hpp"

namespace celkit::track {

namespace {

using Clock = std::chrono::steady_clock;

// Adds the time since `t0` to `into` (when timing) and restarts the clock.
void lap(Clock::time_point& t0, double* into)
{
    const Clock::time_point now = Clock::now();
    if (into) *into += std::chrono::duration<double, std::milli>(now - t0).count();
    t0 = now;
}

}  // namespace

ImageU8 drawing_mask(const ImageI32& labels, const ImageF& grey, const std::vector<Label>& scene_labels,
                     float threshold)
{
    const int w = labels.width(), h = labels.height();
    if (grey.width() != w || grey.height() != h || grey.channels() != 1 || labels.channels() != 1)
        throw InvalidArgument("drawing_mask: labels and grey must be 1-channel images of one size");
    // Breadth first from every shaded pixel into line pixels: ink joins only through ink.
    ImageU8 mask(w, h, 1, 0);
    std::vector<std::size_t> queue;
    for (std::size_t i = 0; i < mask.data().size(); ++i)
        if (scene_labels[static_cast<std::size_t>(labels.data()[i])].kind != LabelKind::transparent) {
            mask.data()[i] = 1;
            queue.push_back(i);
        }
    const auto sw = static_cast<std::size_t>(w);
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const int x = static_cast<int>(queue[head] % sw), y = static_cast<int>(queue[head] / sw);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int qx = x + dx, qy = y + dy;
                if (qx < 0 || qy < 0 || qx >= w || qy >= h || mask.at(qx, qy) || grey.at(qx, qy) >= threshold) continue;
                mask.at(qx, qy) = 1;
                queue.push_back(static_cast<std::size_t>(qy) * sw + static_cast<std::size_t>(qx));
            }
    }
    return mask;
}

std::vector<Scribble> scribbles_of_frame(const Scene& scene, int frame)
{
    std::vector<Scribble> out;
    for (const Scribble& s : scene.scribbles)
        if (s.frame == frame) out.push_back(s);
    return out;
}

FrameState first_frame(const Scene& scene, const ImageF& grey, const SequenceParams& params, const ops::Exec& exec,
                       StepTimes* times)
{
    Clock::time_point t0 = Clock::now();
    // The loader allows an empty list (a scene being set up); painting needs a label to paint with.
    if (scene.labels.empty()) throw InvalidArgument("labels: the scene has none; painting needs at least one");
    FrameState f;
    f.frame = 1;
    f.grey = grey;
    f.scribbles = scribbles_of_frame(scene, 1);
    f.depth = scene.depth;
    f.labels = paint::lazybrush(grey, f.scribbles, static_cast<int>(scene.labels.size()), params.lazybrush, exec);
    lap(t0, times ? &times->paint : nullptr);
    f.coords = ops::identity_coords(grey.width(), grey.height());
    for (const Pin& p : scene.pins) f.pin_points.push_back(p.from);
    return f;
}

FrameState next_frame(const Scene& scene, const FrameState& prev, const ImageF& grey, const SequenceParams& params,
                      const ops::Exec& exec, ImageF* deformation, StepTimes* times)
{
    const int w = prev.grey.width(), h = prev.grey.height();
    if (grey.width() != w || grey.height() != h)
        throw InvalidArgument("frame " + std::to_string(prev.frame + 1) + " is " + std::to_string(grey.width()) + "x" +
                              std::to_string(grey.height()) + ", frame " + std::to_string(prev.frame) + " " +
                              std::to_string(w) + "x" + std::to_string(h) + ": all frames must have one size");
    const int next = prev.frame + 1;
    auto shaded = [&](int label) { return scene.labels[static_cast<std::size_t>(label)].kind != LabelKind::transparent; };

    // Pins of this frame pair: the carried `from` to the scene's `to`.
    std::vector<RegistrationPin> pins;
    for (std::size_t i = 0; i < scene.pins.size(); ++i)
        if (scene.pins[i].frame == next && !std::isnan(prev.pin_points[i].x)) pins.push_back({prev.pin_points[i], scene.pins[i].to});

    // The whole drawing (with its outline ink), then each textured region on its own.
    Clock::time_point t0 = Clock::now();
    const ImageU8 mask = drawing_mask(prev.labels, prev.grey, scene.labels, params.registration.line_threshold);
    bool any = false;
    for (std::size_t i = 0; i < mask.data().size() && !any; ++i) any = shaded(prev.labels.data()[i]);
    ImageF W(w, h, 2, std::numeric_limits<float>::quiet_NaN());
    if (any) W = register_frames(prev.grey, mask, grey, pins, params.registration, exec).deformation;
    lap(t0, times ? &times->registration : nullptr);
    if (params.per_region && any) {
        const render::DepthLayers layers = render::resolve_depth(prev.labels, scene.labels, {});
        for (std::size_t r = 0; r < layers.label.size(); ++r) {
            if (scene.labels[static_cast<std::size_t>(layers.label[r])].kind != LabelKind::texture) continue;
            ImageU8 region(w, h, 1, 0);
            int line_pixels = 0;
            for (std::size_t i = 0; i < region.data().size(); ++i)
                if (layers.region.data()[i] == static_cast<int>(r)) {
                    region.data()[i] = 1;
                    line_pixels += prev.grey.data()[i] < params.registration.line_threshold;
                }
            if (line_pixels < params.min_region_line_pixels) continue;
            if (times) ++times->region_count;
            const ImageF wr = register_frames(prev.grey, region, grey, pins, params.registration, exec).deformation;
            for (std::size_t i = 0; i < region.data().size(); ++i)
                if (region.data()[i] && !std::isnan(wr.data()[i]))
                    for (int c = 0; c < 2; ++c) W.data()[i + static_cast<std::size_t>(c) * region.plane_size()] = wr.data()[i + static_cast<std::size_t>(c) * region.plane_size()];
        }
    }

    lap(t0, times ? &times->regions : nullptr);

    // Paper (transparent labels, but the drawing's outline ink) is not registered: it stays where it
    // is, with the scribbles on it.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (!shaded(prev.labels.at(x, y)) && std::isnan(W.at(x, y, 0)))
                W.at(x, y, 0) = static_cast<float>(x) + 0.5f, W.at(x, y, 1) = static_cast<float>(y) + 0.5f;

    FrameState f;
    f.frame = next;
    f.grey = grey;
    f.scribbles = transfer_scribbles(prev.scribbles, W, w, h);
    for (const Scribble& s : scribbles_of_frame(scene, next)) f.scribbles.push_back(s);
    f.depth = transfer_depth(prev.depth, W, w, h);
    for (const ScenePoint& p : prev.pin_points) {
        const std::optional<ScenePoint> q = std::isnan(p.x) ? std::nullopt : move_point(W, p);
        f.pin_points.push_back(q ? *q : ScenePoint{std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN()});
    }
    lap(t0, times ? &times->carry : nullptr);
    f.labels = paint::lazybrush(grey, f.scribbles, static_cast<int>(scene.labels.size()), params.lazybrush, exec);
    lap(t0, times ? &times->paint : nullptr);
    // A carried constraint can land where it no longer makes sense (both ends in one region, a front on
    // paper, a cycle with the others): keep each one only if it is consistent with those kept before.
    std::vector<DepthConstraint> kept;
    for (const DepthConstraint& c : f.depth) {
        kept.push_back(c);
        if (!render::depth_conflict(f.labels, scene.labels, kept).empty()) kept.pop_back();
    }
    f.depth = std::move(kept);
    lap(t0, times ? &times->carry : nullptr);
    const CoordTransfer pushed = push_coords(prev.coords, prev.labels, W, f.labels, scene.labels);
    f.coords = complete_coords(pushed, f.labels, scene.labels, params.extrapolation, exec);
    lap(t0, times ? &times->coords : nullptr);
    if (deformation) *deformation = std::move(W);
    return f;
}

}  // namespace celkit::track
