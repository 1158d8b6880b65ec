// Region labelling and the input-resolution label map (segment/regions.hpp).
#include <algorithm>
#include <vector>

#include "celkit/segment/regions.hpp"

namespace celkit::segment {

DenseRegions label_regions(const ImageU8& outline, int min_area)
{
    const int w = outline.width(), h = outline.height();
    const std::size_t n = outline.plane_size();
    const std::uint8_t* o = outline.data().data();
    DenseRegions out{ImageI32(w, h, 1), 0};
    std::int32_t* labels = out.labels.data().data();
    std::vector<int> queue;
    for (std::size_t start = 0; start < n; ++start) {
        if (o[start] || labels[start]) continue;
        const std::int32_t id = ++out.count;
        labels[start] = id;
        queue.assign(1, static_cast<int>(start));
        for (std::size_t i = 0; i < queue.size(); ++i) {
            const int p = queue[i], x = p % w, y = p / w;
            auto visit = [&](int q) {
                if (!o[q] && !labels[q]) {
                    labels[q] = id;
                    queue.push_back(q);
                }
            };
            if (x > 0) visit(p - 1);
            if (x + 1 < w) visit(p + 1);
            if (y > 0) visit(p - w);
            if (y + 1 < h) visit(p + w);
        }
        if (static_cast<int>(queue.size()) < min_area) {
            for (int p : queue) labels[p] = -1;  // visited, keeps the scan from restarting here; cleared below
            --out.count;
        }
    }
    for (std::size_t p = 0; p < n; ++p) labels[p] = std::max(labels[p], 0);
    return out;
}

void trim_outlines(DenseRegions& regions, const ImageF& intensity, float ink, int max_distance, float min_gap)
{
    const int w = intensity.width(), h = intensity.height();
    if (regions.labels.width() != w || regions.labels.height() != h)
        throw InvalidArgument("trim_outlines: intensity and labels differ in size");
    std::int32_t* labels = regions.labels.data().data();
    const float* in = intensity.data().data();
    const std::size_t n = intensity.plane_size();
    std::vector<double> sum(static_cast<std::size_t>(regions.count) + 1, 0.0);
    std::vector<int> area(sum.size(), 0);
    for (std::size_t p = 0; p < n; ++p) {
        sum[labels[p]] += in[p];
        ++area[labels[p]];
    }
    std::vector<float> halfway(sum.size(), 0.0f);
    for (std::size_t l = 1; l < sum.size(); ++l) {
        const float mean = area[l] ? static_cast<float>(sum[l] / area[l]) : 2.0f;
        // A region as dark as the ink (a black fill) cannot be told from it: it takes any pixel.
        halfway[l] = mean - ink < min_gap ? -1.0f : 0.5f * (ink + mean);
    }
    // Outline pixels beside a region, then the pixels each reclaimed one exposes (FIFO: in order of
    // distance from the regions, so the nearest region wins and max_distance is a breadth-first depth).
    std::vector<int> queue, depth(n, 0);
    auto neighbours = [w, h](int p, auto&& f) {
        const int x = p % w, y = p / w;
        if (x > 0) f(p - 1);
        if (x + 1 < w) f(p + 1);
        if (y > 0) f(p - w);
        if (y + 1 < h) f(p + w);
    };
    for (std::size_t p = 0; p < n; ++p)
        if (labels[p] == 0) {
            bool beside = false;
            neighbours(static_cast<int>(p), [&](int q) { beside |= labels[q] > 0; });
            if (beside) {
                queue.push_back(static_cast<int>(p));
                depth[p] = 1;
            }
        }
    for (std::size_t i = 0; i < queue.size(); ++i) {
        const int p = queue[i];
        if (labels[p] != 0) continue;
        // The adjacent region whose halfway level the pixel passes by the most.
        std::int32_t best = 0;
        float margin = 0.0f;
        neighbours(p, [&](int q) {
            const std::int32_t l = labels[q];
            if (l > 0 && in[p] - halfway[l] >= margin) {
                margin = in[p] - halfway[l];
                best = l;
            }
        });
        if (!best) continue;
        labels[p] = best;
        if (depth[p] >= max_distance) continue;
        neighbours(p, [&](int q) {
            if (labels[q] != 0) return;
            if (!depth[q]) depth[q] = depth[p] + 1;  // the first exposure is the nearest
            queue.push_back(q);
        });
    }
}

Regions downsample_regions(DenseRegions dense, int supersample)
{
    const int s = supersample;
    if (s < 1 || dense.labels.width() % s || dense.labels.height() % s)
        throw InvalidArgument("downsample_regions: dense size is not a multiple of the supersample factor");
    const int w = dense.labels.width() / s, h = dense.labels.height() / s;
    Regions out{std::move(dense.labels), ImageI32(w, h, 1), 0};
    std::vector<std::int32_t> block(static_cast<std::size_t>(s) * s);
    if (s == 1) out.labels = out.dense;  // one-pixel blocks: the majority is the pixel
    for (int y = 0; y < h && s > 1; ++y)
        for (int x = 0; x < w; ++x) {
            for (int j = 0; j < s; ++j)
                for (int i = 0; i < s; ++i) block[j * s + i] = out.dense.at(s * x + i, s * y + j);
            std::sort(block.begin(), block.end());
            std::int32_t best = block[0];
            int best_run = 0;
            for (std::size_t a = 0; a < block.size();) {
                std::size_t b = a;
                while (b < block.size() && block[b] == block[a]) ++b;
                if (static_cast<int>(b - a) > best_run) {
                    best_run = static_cast<int>(b - a);
                    best = block[a];
                }
                a = b;
            }
            out.labels.at(x, y) = best;
        }
    // Renumber in raster order of the input-resolution map.
    std::vector<std::int32_t> remap(static_cast<std::size_t>(dense.count) + 1, 0);
    for (std::int32_t& l : out.labels.data()) {
        if (l == 0) continue;
        if (!remap[l]) remap[l] = ++out.count;
        l = remap[l];
    }
    for (std::int32_t& l : out.dense.data()) l = remap[l];
    return out;
}

}  // namespace celkit::segment
