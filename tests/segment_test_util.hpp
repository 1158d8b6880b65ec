// Scoring of segmentations against the ground truth of tools/segment_cartoon.hpp: ground-truth regions
// are the 4-connected components of equal shape id among pixels free of outline ink; each is matched
// to the segment with the highest IoU, counted over ink-free pixels only.
#pragma once

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "../tools/segment_cartoon.hpp"
#include "celkit/segment/regions.hpp"

namespace celkit::test {

struct TruthRegion {
    int shape = 0;  // 0 background, i + 1 shape i
    int area = 0;
    int segment = 0;  // best-matching segment id (0: none)
    double iou = 0.0;
};

inline std::vector<TruthRegion> truth_regions(const sample::CartoonArt& art, ImageI32& truth_labels)
{
    const int w = art.shape.width(), h = art.shape.height();
    truth_labels = ImageI32(w, h, 1);
    std::vector<TruthRegion> out;
    std::vector<int> queue;
    for (int start = 0; start < w * h; ++start) {
        if (art.outline.data()[start] || truth_labels.data()[start]) continue;
        const int shape = art.shape.data()[start];
        const int id = static_cast<int>(out.size()) + 1;
        truth_labels.data()[start] = id;
        queue.assign(1, start);
        for (std::size_t i = 0; i < queue.size(); ++i) {
            const int p = queue[i], x = p % w, y = p / w;
            for (int q : {x > 0 ? p - 1 : -1, x + 1 < w ? p + 1 : -1, y > 0 ? p - w : -1, y + 1 < h ? p + w : -1})
                if (q >= 0 && !art.outline.data()[q] && !truth_labels.data()[q] && art.shape.data()[q] == shape) {
                    truth_labels.data()[q] = id;
                    queue.push_back(q);
                }
        }
        out.push_back({shape, static_cast<int>(queue.size()), 0, 0.0});
    }
    return out;
}

// Best IoU per ground-truth region against `labels` (0 = outline, never a match).
inline std::vector<TruthRegion> match_regions(const sample::CartoonArt& art, const ImageI32& labels)
{
    ImageI32 truth;
    std::vector<TruthRegion> regions = truth_regions(art, truth);
    std::map<std::pair<int, int>, int> inter;
    std::map<int, int> seg_area;
    for (std::size_t p = 0; p < labels.plane_size(); ++p) {
        if (art.outline.data()[p]) continue;
        const int s = labels.data()[p];
        ++seg_area[s];
        ++inter[{truth.data()[p], s}];
    }
    for (const auto& [key, n] : inter) {
        const auto [t, s] = key;
        if (s == 0) continue;
        TruthRegion& r = regions[t - 1];
        const double iou = double(n) / double(r.area + seg_area[s] - n);
        if (iou > r.iou) {
            r.iou = iou;
            r.segment = s;
        }
    }
    return regions;
}

// The worst IoU over the ground-truth regions of at least min_area pixels.
inline double min_iou(const std::vector<TruthRegion>& truth, int min_area = 100)
{
    double worst = 1.0;
    for (const TruthRegion& r : truth)
        if (r.area >= min_area) worst = std::min(worst, r.iou);
    return worst;
}

}  // namespace celkit::test
