// Segmentation scribbles (segment/cut.hpp).
#include "celkit/segment/cut.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "celkit/core/error.hpp"
#include "celkit/segment/regions.hpp"
#include "segment/clip_segment.hpp"
#include "segment/grow4.hpp"

namespace celkit::segment {

Segmentation apply_cuts(Segmentation s, const std::vector<std::vector<SelectionPoint>>& cuts)
{
    if (cuts.empty()) return s;
    if (s.dense_labels.empty()) throw InvalidArgument("apply_cuts: empty segmentation");
    const int ss = s.supersample, w = s.dense_labels.width(), h = s.dense_labels.height();
    DenseRegions dense{std::move(s.dense_labels), static_cast<int>(s.regions.size())};
    std::int32_t* labels = dense.labels.data().data();
    std::vector<std::uint8_t> crossed(s.regions.size() + 1, 0);
    // The cut: samples every half dense pixel along each segment (an 8-connected raster).
    for (const auto& cut : cuts)
        for (std::size_t i = 0; i + 1 < cut.size(); ++i) {
            const double x0 = double(cut[i][0]) * ss, y0 = double(cut[i][1]) * ss, x1 = double(cut[i + 1][0]) * ss,
                         y1 = double(cut[i + 1][1]) * ss;
            // Clipped to the grid's box first, so far-off coordinates cost no steps.
            double t0 = 0.0, t1 = 1.0;
            if (!clip_segment(x0, y0, x1, y1, w, h, t0, t1)) continue;
            const double dx = x1 - x0, dy = y1 - y0;
            const double len = std::hypot(dx, dy) * (t1 - t0);
            const auto steps = static_cast<long long>(std::ceil(2.0 * len));
            for (long long k = 0; k <= steps; ++k) {
                const double t = steps ? t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(steps) : t0;
                const double x = x0 + (x1 - x0) * t, y = y0 + (y1 - y0) * t;
                if (!(x >= 0.0 && y >= 0.0 && x < w && y < h)) continue;
                const std::size_t p = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
                if (labels[p] > 0) {
                    crossed[static_cast<std::size_t>(labels[p])] = 1;
                    labels[p] = 0;
                }
            }
        }
    // Parts of the crossed regions: the first keeps the id, the others are new.
    std::vector<std::int32_t> parent(crossed.size());
    for (std::size_t l = 0; l < parent.size(); ++l) parent[l] = static_cast<std::int32_t>(l);
    std::vector<std::uint8_t> seen(crossed.size(), 0), visited(dense.labels.plane_size(), 0);
    std::vector<int> queue;
    for (std::size_t start = 0; start < dense.labels.plane_size(); ++start) {
        const std::int32_t l = labels[start];
        // visited first: a pixel relabelled with a new id (past the crossed flags) was visited.
        if (l <= 0 || visited[start] || !crossed[static_cast<std::size_t>(l)]) continue;
        std::int32_t id = l;
        if (seen[static_cast<std::size_t>(l)]) {
            id = ++dense.count;
            parent.push_back(l);
        }
        seen[static_cast<std::size_t>(l)] = 1;
        visited[start] = 1;
        queue.assign(1, static_cast<int>(start));
        grow4(queue, w, h, [&](int, int q) {
            if (labels[q] != l || visited[q]) return false;
            visited[q] = 1;
            return true;
        });
        for (const int p : queue) labels[p] = id;
    }
    const ImageI32 before = dense.labels;
    Regions regions = downsample_regions(std::move(dense), ss);
    Segmentation out;
    out.sigma = s.sigma;
    out.supersample = ss;
    out.palette = std::move(s.palette);
    out.times = std::move(s.times);
    out.regions.resize(static_cast<std::size_t>(regions.count));
    std::vector<std::uint8_t> filled(out.regions.size() + 1, 0);
    for (std::size_t p = 0; p < regions.dense.plane_size(); ++p) {
        const std::int32_t id = regions.dense.data()[p];
        if (id <= 0 || filled[static_cast<std::size_t>(id)]) continue;
        filled[static_cast<std::size_t>(id)] = 1;
        out.regions[static_cast<std::size_t>(id - 1)] =
            s.regions[static_cast<std::size_t>(parent[static_cast<std::size_t>(before.data()[p])] - 1)];
        out.regions[static_cast<std::size_t>(id - 1)].area = 0;
    }
    for (const std::int32_t id : regions.labels.data())
        if (id > 0) ++out.regions[static_cast<std::size_t>(id - 1)].area;
    out.labels = std::move(regions.labels);
    out.dense_labels = std::move(regions.dense);
    out.dense_outline = ImageU8(w, h, 1);
    for (std::size_t p = 0; p < out.dense_outline.plane_size(); ++p)
        out.dense_outline.data()[p] = out.dense_labels.data()[p] == 0 ? 1 : 0;
    return out;
}

}  // namespace celkit::segment
