// Splitting regions along colour steps (segment/colour_split.hpp).
#include "celkit/segment/colour_split.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "celkit/core/error.hpp"
#include "segment/grow4.hpp"

namespace celkit::segment {

namespace {

// Squared CIE76 difference between the mean colours of the region's pixels in the 2 x 3 blocks on the
// two sides of (x, y) (columns x-2, x-1 against x+1, x+2 over rows y-1..y+1; transposed when
// !horizontal), or -1 when a side has fewer than two pixels of the region l (beside the outline, the
// rows that are still region count: a colour edge runs up to the line).
float step2(const ImageF& lab, const std::int32_t* labels, int w, int h, int x, int y, bool horizontal, std::int32_t l)
{
    float a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
    int na = 0, nb = 0;
    auto add = [&](int u, int v, float* sum, int& count) {
        if (u < 0 || v < 0 || u >= w || v >= h) return;
        const std::size_t q = static_cast<std::size_t>(v) * w + u;
        if (labels[q] != l) return;
        for (int c = 0; c < 3; ++c) sum[c] += lab.plane(c)[q];
        ++count;
    };
    for (int across = 1; across <= 2; ++across)
        for (int along = -1; along <= 1; ++along) {
            if (horizontal) {
                add(x - across, y + along, a, na);
                add(x + across, y + along, b, nb);
            } else {
                add(x + along, y - across, a, na);
                add(x + along, y + across, b, nb);
            }
        }
    if (na < 2 || nb < 2) return -1.0f;
    float sum = 0.0f;
    for (int c = 0; c < 3; ++c) {
        const float d = a[c] / static_cast<float>(na) - b[c] / static_cast<float>(nb);
        sum += d * d;
    }
    return sum;
}

}  // namespace

int split_colour_regions(Regions& regions, const ImageF& lab, int supersample, const ColourSplitParams& params)
{
    if (!params.enabled || regions.count == 0) return 0;
    const int w = regions.labels.width(), h = regions.labels.height();
    if (lab.width() != w || lab.height() != h || lab.channels() != 3)
        throw InvalidArgument("split_colour_regions: the Lab image must match the label map");
    const std::size_t n = regions.labels.plane_size();
    std::int32_t* labels = regions.labels.data().data();
    const float limit = params.edge_delta_e * params.edge_delta_e;
    // 1. Edge pixels.
    std::vector<std::uint8_t> edge(n, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            const std::int32_t l = labels[p];
            if (l == 0) continue;
            edge[p] =
                step2(lab, labels, w, h, x, y, true, l) >= limit || step2(lab, labels, w, h, x, y, false, l) >= limit;
        }
    // 2. Parts: 4-connected components of non-edge pixels of one region.
    std::vector<std::int32_t> part(n, 0);
    std::vector<int> part_area(1, 0), part_region(1, 0), queue;
    for (std::size_t start = 0; start < n; ++start) {
        if (labels[start] == 0 || edge[start] || part[start]) continue;
        const std::int32_t l = labels[start], id = static_cast<std::int32_t>(part_area.size());
        part[start] = id;
        queue.assign(1, static_cast<int>(start));
        grow4(queue, w, h, [&](int, int q) {
            if (labels[q] != l || edge[q] || part[q]) return false;
            part[q] = id;
            return true;
        });
        part_area.push_back(static_cast<int>(queue.size()));
        part_region.push_back(l);
    }
    // A part's size counts the edge pixels of its region nearest to it (breadth-first from every part):
    // the edge band, two pixels on each side of a step, would otherwise eat the rim of a small part
    // (an eye's white of 300 px keeps half of it) and not that of a large one.
    {
        std::vector<std::int32_t> owner(part);
        queue.clear();
        for (std::size_t p = 0; p < n; ++p)
            if (owner[p]) queue.push_back(static_cast<int>(p));
        grow4(queue, w, h, [&](int p, int q) {
            if (owner[q] || labels[q] != labels[p]) return false;
            owner[q] = owner[p];
            return true;
        });
        for (std::size_t p = 0; p < n; ++p)
            if (owner[p] && !part[p]) ++part_area[static_cast<std::size_t>(owner[p])];
    }
    std::vector<int> kept_parts(static_cast<std::size_t>(regions.count) + 1, 0);
    for (std::size_t id = 1; id < part_area.size(); ++id)
        if (part_area[id] >= params.min_area) ++kept_parts[static_cast<std::size_t>(part_region[id])];
    // 3. Regions with two or more kept parts: every pixel to the nearest kept part (multi-source BFS
    // within the region). New ids after the existing ones.
    std::vector<std::int32_t> new_label(part_area.size(), 0), assigned(n, 0);
    std::int32_t next = regions.count;
    std::vector<std::uint8_t> first_seen(static_cast<std::size_t>(regions.count) + 1, 0);
    int added = 0;
    for (std::size_t id = 1; id < part_area.size(); ++id) {
        const auto l = static_cast<std::size_t>(part_region[id]);
        if (kept_parts[l] < 2 || part_area[id] < params.min_area) continue;
        if (!first_seen[l]) {
            first_seen[l] = 1;
            new_label[id] = static_cast<std::int32_t>(l);
        } else {
            new_label[id] = ++next;
            ++added;
        }
    }
    if (added == 0) return 0;
    queue.clear();
    for (std::size_t p = 0; p < n; ++p)
        if (part[p] && new_label[static_cast<std::size_t>(part[p])]) {
            assigned[p] = new_label[static_cast<std::size_t>(part[p])];
            queue.push_back(static_cast<int>(p));
        }
    grow4(queue, w, h, [&](int p, int q) {
        if (assigned[q] || labels[q] != labels[p]) return false;
        assigned[q] = assigned[p];
        return true;
    });
    // The dense map: a dense pixel of a split region takes its input pixel's new label, or that of an
    // input pixel of its region beside it (its input pixel's majority went to the outline or another
    // region), else keeps the old id.
    const int s = supersample, dw = regions.dense.width();
    std::int32_t* dense = regions.dense.data().data();
    for (std::size_t d = 0; d < regions.dense.plane_size(); ++d) {
        const std::int32_t l = dense[d];
        if (l == 0 || kept_parts[static_cast<std::size_t>(l)] < 2) continue;
        const int x = static_cast<int>(d % dw) / s, y = static_cast<int>(d / dw) / s;
        std::int32_t to = 0;
        for (int r = 0; r <= 1 && !to; ++r)
            for (int v = std::max(y - r, 0); v <= std::min(y + r, h - 1) && !to; ++v)
                for (int u = std::max(x - r, 0); u <= std::min(x + r, w - 1); ++u) {
                    const std::size_t q = static_cast<std::size_t>(v) * w + u;
                    if (labels[q] == l && assigned[q]) {
                        to = assigned[q];
                        break;
                    }
                }
        dense[d] = to ? to : l;
    }
    for (std::size_t p = 0; p < n; ++p)
        if (assigned[p]) labels[p] = assigned[p];
    // Renumber in raster order of the input map.
    std::vector<std::int32_t> remap(static_cast<std::size_t>(next) + 1, 0);
    std::int32_t count = 0;
    for (std::size_t p = 0; p < n; ++p) {
        std::int32_t& l = labels[p];
        if (l == 0) continue;
        if (!remap[static_cast<std::size_t>(l)]) remap[static_cast<std::size_t>(l)] = ++count;
        l = remap[static_cast<std::size_t>(l)];
    }
    for (std::size_t d = 0; d < regions.dense.plane_size(); ++d) dense[d] = remap[static_cast<std::size_t>(dense[d])];
    regions.count = count;
    return added;
}

}  // namespace celkit::segment
