// LazyBrush (paint/lazybrush.hpp): prefilter, reach, and the sequence of two-label cuts.
#include "celkit/paint/lazybrush.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "celkit/ops/log_filter.hpp"
#include "grid_cut.hpp"

namespace celkit::paint {

namespace {

constexpr float kHard = 1e30f;  // "infinite" terminal capacity: far above any cut through the grid

float segment_distance2(float px, float py, const ScenePoint& a, const ScenePoint& b)
{
    const float dx = b.x - a.x, dy = b.y - a.y;
    const float len2 = dx * dx + dy * dy;
    float t = len2 > 0.0f ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0.0f;
    t = std::clamp(t, 0.0f, 1.0f);
    const float ex = a.x + t * dx - px, ey = a.y + t * dy - py;
    return ex * ex + ey * ey;
}

}  // namespace

ImageI32 rasterize_scribbles(const std::vector<Scribble>& scribbles, int width, int height, ImageU8* hard,
                             ImageF* widths)
{
    ImageI32 out(width, height, 1, -1);
    if (hard) *hard = ImageU8(width, height, 1, 0);
    if (widths) *widths = ImageF(width, height, 1, 0.0f);
    for (const Scribble& s : scribbles) {
        const float r = 0.5f * s.width;
        for (std::size_t k = 0; k < s.points.size(); ++k) {
            const ScenePoint& a = s.points[k];
            const ScenePoint& b = s.points[k + 1 < s.points.size() ? k + 1 : k];
            const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - r)));
            const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + r)));
            const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - r)));
            const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + r)));
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x)
                    // Pixel centres at (x + 0.5, y + 0.5): a point lies in pixel (floor(x), floor(y)).
                    if (segment_distance2(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f, a, b) <=
                        std::max(r * r, 0.25f)) {
                        out.at(x, y) = s.label;
                        if (hard) hard->at(x, y) = s.hard ? 1 : 0;
                        if (widths) widths->at(x, y) = s.width;
                    }
        }
    }
    return out;
}

ImageI32 lazybrush(const ImageF& intensity, const std::vector<Scribble>& scribbles, int label_count,
                   const LazyBrushParams& params, const ops::Exec& exec)
{
    if (intensity.empty() || intensity.channels() != 1) throw InvalidArgument("lazybrush: intensity must be 1 channel");
    if (label_count < 1) throw InvalidArgument("lazybrush: at least one label");
    if (params.background_label < 0 || params.background_label >= label_count)
        throw InvalidArgument("lazybrush: background label " + std::to_string(params.background_label) + " out of range");
    for (const Scribble& s : scribbles)
        if (s.label < 0 || s.label >= label_count)
            throw InvalidArgument("lazybrush: scribble label " + std::to_string(s.label) + " out of range");
    const int w = intensity.width(), h = intensity.height();
    const std::size_t n = intensity.plane_size();

    // Prefiltered intensity: dark lines boosted by the LoG response (negative on them).
    ImageF boosted = intensity;
    if (params.prefilter_sigma > 0.0f) {
        const ImageF response = ops::log_filter(intensity, {params.prefilter_sigma, 1}, exec);
        for (std::size_t i = 0; i < n; ++i)
            boosted.data()[i] =
                std::clamp(intensity.data()[i] + params.boost * std::min(response.data()[i], 0.0f), 0.0f, 1.0f);
    }
    ImageU8 hard;
    ImageF widths;
    const ImageI32 scribbled = rasterize_scribbles(scribbles, w, h, &hard, &widths);

    // Reach: flood from the scribbles over non-line pixels; line pixels next to reached ones join.
    std::vector<unsigned char> reached(n, 0);
    std::vector<std::size_t> queue;
    auto is_line = [&](std::size_t i) { return boosted.data()[i] < params.line_threshold; };
    for (std::size_t i = 0; i < n; ++i)
        if (scribbled.data()[i] >= 0) {
            reached[i] = 1;
            queue.push_back(i);
        }
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const std::size_t i = queue[head];
        if (is_line(i) && scribbled.data()[i] < 0) continue;  // lines are reached but do not spread
        const std::size_t x = i % static_cast<std::size_t>(w), y = i / static_cast<std::size_t>(w);
        const std::size_t nb[4] = {x > 0 ? i - 1 : i, x + 1 < static_cast<std::size_t>(w) ? i + 1 : i,
                                   y > 0 ? i - static_cast<std::size_t>(w) : i,
                                   y + 1 < static_cast<std::size_t>(h) ? i + static_cast<std::size_t>(w) : i};
        for (std::size_t j : nb)
            if (!reached[j]) {
                reached[j] = 1;
                queue.push_back(j);
            }
    }

    ImageI32 labels(w, h, 1, -1);
    for (std::size_t i = 0; i < n; ++i)
        if (!reached[i]) labels.data()[i] = params.background_label;

    // The labels that have scribbles, in label order: each is cut against those after it.
    std::vector<int> order;
    for (const Scribble& s : scribbles) order.push_back(s.label);
    std::sort(order.begin(), order.end());
    order.erase(std::unique(order.begin(), order.end()), order.end());
    const float k = 2.0f * static_cast<float>(w + h);
    auto smooth = [&](std::size_t a, std::size_t b) {
        return 1.0f + k * std::min(boosted.data()[a], boosted.data()[b]);
    };
    for (std::size_t li = 0; li + 1 < order.size(); ++li) {
        const int label = order[li];
        detail::GridCut cut(w, h);
        auto open = [&](std::size_t i) { return labels.data()[i] < 0; };
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
                if (!open(i)) continue;
                if (x + 1 < w && open(i + 1)) cut.set_right(x, y, smooth(i, i + 1));
                if (y + 1 < h && open(i + static_cast<std::size_t>(w))) cut.set_down(x, y, smooth(i, i + static_cast<std::size_t>(w)));
                const int s = scribbled.data()[i];
                if (s < 0) continue;
                const float strength = hard.data()[i] ? kHard : params.lambda * k / std::max(1.0f, widths.data()[i]);
                if (s == label) cut.set_terminals(x, y, strength, 0.0f);
                else cut.set_terminals(x, y, 0.0f, strength);  // a later label (earlier ones are assigned)
            }
        cut.solve();
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
                if (open(i) && cut.source_side(x, y)) labels.data()[i] = label;
            }
    }
    const int last = order.empty() ? params.background_label : order.back();
    for (int& v : labels.data())
        if (v < 0) v = last;
    return labels;
}

}  // namespace celkit::paint
