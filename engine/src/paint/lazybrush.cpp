// LazyBrush (paint/lazybrush.hpp): prefilter, reach, and the sequence of two-label cuts.
#include "celkit/paint/lazybrush.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "celkit/ops/components.hpp"
#include "celkit/ops/distance.hpp"
#include "celkit/ops/log_filter.hpp"
#include "cut_graph.hpp"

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

LazyBrush::LazyBrush(const ImageF& intensity, int label_count, const LazyBrushParams& params, const ops::Exec& exec)
    : label_count_(label_count), params_(params)
{
    if (intensity.empty() || intensity.channels() != 1) throw InvalidArgument("lazybrush: intensity must be 1 channel");
    if (label_count < 1) throw InvalidArgument("lazybrush: at least one label");
    if (params.background_label < 0 || params.background_label >= label_count)
        throw InvalidArgument("lazybrush: background label " + std::to_string(params.background_label) + " out of range");
    // Prefiltered intensity: dark lines boosted by the LoG response (negative on them).
    boosted_ = intensity;
    if (params.prefilter_sigma > 0.0f) {
        const ImageF response = ops::log_filter(intensity, {params.prefilter_sigma, 1}, exec);
        for (std::size_t i = 0; i < boosted_.data().size(); ++i)
            boosted_.data()[i] =
                std::clamp(intensity.data()[i] + params.boost * std::min(response.data()[i], 0.0f), 0.0f, 1.0f);
    }
    // Deep paper: farther than contract_distance from every line pixel (Euclidean, pixel centres).
    deep_.assign(boosted_.plane_size(), 0);
    if (params.contract_distance > 0.0f) {
        ops::DistanceParams dp;
        dp.nearest = false;
        dp.allow_empty = true;
        const ImageF distance =
            ops::distance_transform_cpu(ops::features_below(boosted_, params.line_threshold), dp).distance;
        for (std::size_t i = 0; i < deep_.size(); ++i) deep_[i] = distance.data()[i] > params.contract_distance;
    }
}

void LazyBrush::validate(const std::vector<Scribble>& scribbles) const
{
    for (const Scribble& s : scribbles)
        if (s.label < 0 || s.label >= label_count_)
            throw InvalidArgument("lazybrush: scribble label " + std::to_string(s.label) + " out of range");
}

void LazyBrush::rasterize(const std::vector<Scribble>& scribbles)
{
    scribbles_ = scribbles;
    scribbled_ = rasterize_scribbles(scribbles, boosted_.width(), boosted_.height(), &hard_, &widths_);
}

// Flood from the scribbles over non-line pixels; line pixels next to reached ones join but do not spread.
void LazyBrush::flood_reach()
{
    const std::size_t w = static_cast<std::size_t>(boosted_.width()), h = static_cast<std::size_t>(boosted_.height());
    const std::size_t n = w * h;
    reached_.assign(n, 0);
    std::vector<std::size_t> queue;
    for (std::size_t i = 0; i < n; ++i)
        if (scribbled_.data()[i] >= 0) {
            reached_[i] = 1;
            queue.push_back(i);
        }
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const std::size_t i = queue[head];
        if (boosted_.data()[i] < params_.line_threshold && scribbled_.data()[i] < 0) continue;
        for (std::size_t j : ops::neighbours4(i, w, h))
            if (!reached_[j]) {
                reached_[j] = 1;
                queue.push_back(j);
            }
    }
}

// Runs the cuts of `order` (ascending labels with scribbles) over the unassigned pixels (label -1);
// the last label takes what is left. An assigned, reached neighbour with a later label (only in a
// repaint) holds its side of the cut: its edge becomes a sink link.
void LazyBrush::cut_sequence(const std::vector<int>& order)
{
    const int w = boosted_.width(), h = boosted_.height();
    const std::size_t sw = static_cast<std::size_t>(w), sh = static_cast<std::size_t>(h), n = boosted_.plane_size();
    const float k = 2.0f * static_cast<float>(w + h);
    const float* bright = boosted_.data().data();
    int* labels = labels_.data().data();
    auto smooth = [&](std::size_t a, std::size_t b) { return 1.0f + k * std::min(bright[a], bright[b]); };
    std::vector<int> component(n, -1);
    std::vector<std::size_t> members, area;
    constexpr std::uint32_t kNone = ~std::uint32_t{0};
    std::vector<std::uint32_t> node(n, kNone);
    for (std::size_t li = 0; li + 1 < order.size(); ++li) {
        const int label = order[li];
        std::fill(component.begin(), component.end(), -1);
        int next_component = 0;
        for (std::size_t seed = 0; seed < n; ++seed) {
            if (labels[seed] >= 0 || component[seed] >= 0) continue;
            // One component of the open pixels: its members, bounding box and seeds of either side.
            const int id = next_component++;
            members.clear();
            members.push_back(seed);
            component[seed] = id;
            int x0 = w, y0 = h, x1 = -1, y1 = -1;
            bool source = false, sink = false;
            for (std::size_t head = 0; head < members.size(); ++head) {
                const std::size_t i = members[head];
                const int x = static_cast<int>(i % sw), y = static_cast<int>(i / sw);
                x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
                const int s = scribbled_.data()[i];
                if (s == label) source = true;
                else if (s >= 0) sink = true;
                for (std::size_t j : ops::neighbours4(i, sw, sh)) {
                    if (j == i) continue;
                    if (labels[j] < 0) {
                        if (component[j] < 0) {
                            component[j] = id;
                            members.push_back(j);
                        }
                    } else if (reached_[j] && labels[j] > label) {
                        sink = true;
                    }
                }
            }
            if (!source) continue;  // all of it stays for the later labels
            if (!sink) {             // nothing pulls it away: all of it takes the label
                for (std::size_t i : members) labels[i] = label;
                continue;
            }
            // Graph nodes: one per pixel near a line, one per connected area of deep paper.
            std::size_t nodes = 0;
            for (std::size_t i : members) node[i] = kNone;
            for (std::size_t i : members) {
                if (node[i] != kNone) continue;
                node[i] = static_cast<std::uint32_t>(nodes);
                if (deep_[i]) {
                    area.assign(1, i);
                    for (std::size_t head = 0; head < area.size(); ++head) {
                        for (std::size_t j : ops::neighbours4(area[head], sw, sh))
                            if (component[j] == id && deep_[j] && node[j] == kNone) {
                                node[j] = static_cast<std::uint32_t>(nodes);
                                area.push_back(j);
                            }
                    }
                }
                ++nodes;
            }
            detail::CutGraph cut(nodes);
            for (std::size_t i : members) {
                const int x = static_cast<int>(i % sw), y = static_cast<int>(i / sw);
                if (x + 1 < w && component[i + 1] == id && node[i + 1] != node[i])
                    cut.add_edge(node[i], node[i + 1], smooth(i, i + 1));
                if (y + 1 < h && component[i + sw] == id && node[i + sw] != node[i])
                    cut.add_edge(node[i], node[i + sw], smooth(i, i + sw));
                float to_source = 0.0f, to_sink = 0.0f;
                for (std::size_t j : ops::neighbours4(i, sw, sh))
                    if (j != i && labels[j] >= 0 && reached_[j] && labels[j] > label) to_sink += smooth(i, j);
                const int s = scribbled_.data()[i];
                if (s >= 0) {
                    const float strength =
                        hard_.data()[i] ? kHard : params_.lambda * k / std::max(1.0f, widths_.data()[i]);
                    (s == label ? to_source : to_sink) += strength;
                }
                if (to_source > 0.0f || to_sink > 0.0f) cut.add_terminals(node[i], to_source, to_sink);
            }
            cut.solve();
            ++cuts_;
            cut_pixels_ += members.size();
            cut_nodes_ += nodes;
            for (std::size_t i : members)
                if (cut.source_side(node[i])) labels[i] = label;
        }
    }
    const int last = order.empty() ? params_.background_label : order.back();
    for (std::size_t i = 0; i < n; ++i)
        if (labels[i] < 0) labels[i] = last;
}

namespace {

std::vector<int> scribbled_labels(const std::vector<Scribble>& scribbles)
{
    std::vector<int> order;
    for (const Scribble& s : scribbles) order.push_back(s.label);
    std::sort(order.begin(), order.end());
    order.erase(std::unique(order.begin(), order.end()), order.end());
    return order;
}

}  // namespace

const ImageI32& LazyBrush::paint(const std::vector<Scribble>& scribbles)
{
    validate(scribbles);
    cuts_ = 0;
    cut_pixels_ = 0;
    cut_nodes_ = 0;
    rasterize(scribbles);
    flood_reach();
    labels_ = ImageI32(boosted_.width(), boosted_.height(), 1, -1);
    for (std::size_t i = 0; i < reached_.size(); ++i)
        if (!reached_[i]) labels_.data()[i] = params_.background_label;
    cut_sequence(scribbled_labels(scribbles));
    painted_ = true;
    return labels_;
}

const ImageI32& LazyBrush::repaint(const std::vector<Scribble>& scribbles)
{
    if (!painted_) return paint(scribbles);
    validate(scribbles);
    const ImageI32 old_scribbled = scribbled_;
    const ImageU8 old_hard = hard_;
    const ImageF old_widths = widths_;
    const std::vector<unsigned char> old_reached = reached_;
    const std::vector<int> old_order = scribbled_labels(scribbles_);
    rasterize(scribbles);
    flood_reach();
    const std::size_t n = reached_.size();

    // The labels to recut: under every changed scribble pixel (old painting) and of the scribbles there.
    std::vector<unsigned char> recut(static_cast<std::size_t>(label_count_), 0);
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
        const bool differs = scribbled_.data()[i] != old_scribbled.data()[i] || hard_.data()[i] != old_hard.data()[i] ||
                             widths_.data()[i] != old_widths.data()[i] || reached_[i] != old_reached[i];
        if (!differs) continue;
        changed = true;
        recut[static_cast<std::size_t>(labels_.data()[i])] = 1;
        if (old_scribbled.data()[i] >= 0) recut[static_cast<std::size_t>(old_scribbled.data()[i])] = 1;
        if (scribbled_.data()[i] >= 0) recut[static_cast<std::size_t>(scribbled_.data()[i])] = 1;
    }
    if (!changed) return labels_;
    const std::vector<int> all = scribbled_labels(scribbles);
    std::vector<int> order;
    for (int l = 0; l < label_count_; ++l) {
        if (!recut[static_cast<std::size_t>(l)]) continue;
        const bool had = std::binary_search(old_order.begin(), old_order.end(), l);
        const bool has = std::binary_search(all.begin(), all.end(), l);
        if (had && !has) return paint(scribbles);  // its regions must go to their neighbours
        if (has) order.push_back(l);
    }
    if (order.empty()) return paint(scribbles);
    cuts_ = 0;
    cut_pixels_ = 0;
    cut_nodes_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
        int& l = labels_.data()[i];
        if (!reached_[i]) l = params_.background_label;
        else if (recut[static_cast<std::size_t>(l)] || !old_reached[i]) l = -1;
    }
    cut_sequence(order);
    return labels_;
}

ImageI32 lazybrush(const ImageF& intensity, const std::vector<Scribble>& scribbles, int label_count,
                   const LazyBrushParams& params, const ops::Exec& exec)
{
    LazyBrush brush(intensity, label_count, params, exec);
    return brush.paint(scribbles);
}

}  // namespace celkit::paint
