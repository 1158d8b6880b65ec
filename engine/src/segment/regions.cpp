// Region labelling and the input-resolution label map (segment/regions.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "celkit/ops/components.hpp"
#include "celkit/segment/regions.hpp"

namespace celkit::segment {

DenseRegions label_regions(const ImageU8& outline, int min_area)
{
    const int w = outline.width(), h = outline.height();
    const std::uint8_t* o = outline.data().data();
    const ops::Components c = ops::components4(
        w, h, [&](std::size_t p) { return o[p] == 0; }, [](std::size_t, std::size_t) { return true; });
    // Regions of at least min_area pixels, numbered 1, 2, ... in the scan order of their first pixel.
    std::vector<int> area(static_cast<std::size_t>(c.count()), 0);
    for (const std::int32_t id : c.id)
        if (id >= 0) ++area[static_cast<std::size_t>(id)];
    std::vector<std::int32_t> number(area.size(), 0);
    DenseRegions out{ImageI32(w, h, 1), 0};
    for (std::size_t k = 0; k < area.size(); ++k)
        if (area[k] >= min_area) number[k] = ++out.count;
    std::int32_t* labels = out.labels.data().data();
    for (std::size_t p = 0; p < c.id.size(); ++p) labels[p] = c.id[p] < 0 ? 0 : number[static_cast<std::size_t>(c.id[p])];
    return out;
}

namespace {

// 3-4 chamfer distance (units of 1/3 pixel) from each pixel of `inside` to the nearest pixel outside it;
// pixels beyond the image do not count as outside.
std::vector<int> chamfer_to_outside(const std::vector<std::uint8_t>& inside, int w, int h)
{
    constexpr int far = std::numeric_limits<int>::max() / 2;
    std::vector<int> d(inside.size());
    for (std::size_t p = 0; p < inside.size(); ++p) d[p] = inside[p] ? far : 0;
    for (int y = 0; y < h; ++y) {
        int* row = d.data() + static_cast<std::size_t>(y) * w;
        const int* up = y > 0 ? row - w : nullptr;
        for (int x = 0; x < w; ++x) {
            if (!row[x]) continue;
            int v = row[x];
            if (x > 0) v = std::min(v, row[x - 1] + 3);
            if (up) {
                v = std::min(v, up[x] + 3);
                if (x > 0) v = std::min(v, up[x - 1] + 4);
                if (x + 1 < w) v = std::min(v, up[x + 1] + 4);
            }
            row[x] = v;
        }
    }
    for (int y = h - 1; y >= 0; --y) {
        int* row = d.data() + static_cast<std::size_t>(y) * w;
        const int* down = y + 1 < h ? row + w : nullptr;
        for (int x = w - 1; x >= 0; --x) {
            if (!row[x]) continue;
            int v = row[x];
            if (x + 1 < w) v = std::min(v, row[x + 1] + 3);
            if (down) {
                v = std::min(v, down[x] + 3);
                if (x + 1 < w) v = std::min(v, down[x + 1] + 4);
                if (x > 0) v = std::min(v, down[x - 1] + 4);
            }
            row[x] = v;
        }
    }
    return d;
}

}  // namespace

int merge_stroke_cores(DenseRegions& regions, const ImageF& intensity, float ink, float paper, int supersample,
                       const StrokeCoreParams& params)
{
    const int w = intensity.width(), h = intensity.height();
    if (regions.labels.width() != w || regions.labels.height() != h)
        throw InvalidArgument("merge_stroke_cores: intensity and labels differ in size");
    std::int32_t* labels = regions.labels.data().data();
    const float* in = intensity.data().data();
    const std::size_t n = intensity.plane_size();
    const std::size_t count = static_cast<std::size_t>(regions.count) + 1;
    std::vector<double> sum(count, 0.0);
    std::vector<long long> area(count, 0);
    for (std::size_t p = 0; p < n; ++p) {
        sum[static_cast<std::size_t>(labels[p])] += in[p];
        ++area[static_cast<std::size_t>(labels[p])];
    }
    const float contrast = std::max(paper - ink, 1e-3f);
    std::vector<std::uint8_t> candidate(count, 0);
    bool any = false;
    for (std::size_t l = 1; l < count; ++l) {
        if (area[l] > 0 && sum[l] / static_cast<double>(area[l]) - ink <= params.ink_gap * contrast) {
            candidate[l] = 1;
            any = true;
        }
    }
    if (!any) return 0;
    // Dark ink: outline or candidate pixels darker than halfway to the paper. Its wide part is its
    // opening by a disk of diameter max_width: the pixels within r of a pixel farther than r from
    // anything else (chamfer units: 3 per dense pixel).
    const float halfway = ink + 0.5f * contrast;
    std::vector<std::uint8_t> mask(n);
    for (std::size_t p = 0; p < n; ++p)
        mask[p] = in[p] <= halfway && (labels[p] == 0 || candidate[static_cast<std::size_t>(labels[p])]);
    const int r = static_cast<int>(std::lround(1.5 * params.max_width * supersample));
    std::vector<int> d = chamfer_to_outside(mask, w, h);
    for (std::size_t p = 0; p < n; ++p) mask[p] = d[p] <= r;  // outside the eroded ink
    d = chamfer_to_outside(mask, w, h);                       // distance to the eroded ink
    // A core is line ink but where thick strokes cross; a dark fill has a wide part (its thin parts, a
    // ring beside a pupil or a tip, stay with it).
    std::vector<long long> wide(count, 0);
    for (std::size_t p = 0; p < n; ++p) {
        const auto l = static_cast<std::size_t>(labels[p]);
        if (candidate[l] && d[p] <= r) ++wide[l];
    }
    std::vector<std::uint8_t> merge(count, 0);
    int merged = 0;
    for (std::size_t l = 1; l < count; ++l)
        if (candidate[l] && 5 * wide[l] < area[l]) {
            merge[l] = 1;
            ++merged;
        }
    if (merged)
        for (std::size_t p = 0; p < n; ++p)
            if (merge[static_cast<std::size_t>(labels[p])]) labels[p] = 0;
    return merged;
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
    // distance from the regions, so the nearest region wins). own: a reclaimed pixel's breadth-first
    // depth from its region's own pixels (0 on them), which max_distance bounds.
    std::vector<int> queue, own(n, 0);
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
            if (beside) queue.push_back(static_cast<int>(p));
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
        int depth = max_distance;
        neighbours(p, [&](int q) {
            if (labels[q] == best) depth = std::min(depth, own[q] + 1);
        });
        labels[p] = best;
        own[p] = depth;
        if (depth >= max_distance) continue;
        neighbours(p, [&](int q) {
            if (labels[q] == 0) queue.push_back(q);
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
