// Faces of vectorization (vector/faces.hpp): regions, outline components and fragment masks.
#include <array>

#include "celkit/vector/faces.hpp"

namespace celkit::vector {

namespace {

// Fragment outline: an outline pixel stays when one of its two nearest regions (geodesic distance
// through outline pixels, 4-neighbours) is kept. Multi-source breadth-first search in which every
// pixel accepts the first two distinct regions that reach it; BFS order makes those the nearest two.
std::vector<bool> fragment_outline(const ImageI32& labels, const std::vector<bool>& keep)
{
    const int w = labels.width(), h = labels.height();
    const std::size_t n = labels.plane_size();
    const std::int32_t* l = labels.data().data();
    std::vector<std::array<std::int32_t, 2>> nearest(n, {0, 0});
    struct Item {
        int pixel;
        std::int32_t region;
    };
    std::vector<Item> queue;
    for (std::size_t p = 0; p < n; ++p)
        if (l[p] > 0) queue.push_back({static_cast<int>(p), l[p]});
    for (std::size_t i = 0; i < queue.size(); ++i) {
        const auto [p, r] = queue[i];
        const int x = p % w, y = p / w;
        auto visit = [&](int q) {
            if (l[q] != 0) return;
            auto& s = nearest[static_cast<std::size_t>(q)];
            if (s[0] == r || s[1] == r || s[1] != 0) return;
            s[s[0] == 0 ? 0 : 1] = r;
            queue.push_back({q, r});
        };
        if (x > 0) visit(p - 1);
        if (x + 1 < w) visit(p + 1);
        if (y > 0) visit(p - w);
        if (y + 1 < h) visit(p + w);
    }
    std::vector<bool> in(n, false);
    for (std::size_t p = 0; p < n; ++p)
        if (l[p] == 0)
            in[p] = keep[static_cast<std::size_t>(nearest[p][0])] || keep[static_cast<std::size_t>(nearest[p][1])];
    return in;
}

}  // namespace

FaceMap label_faces(const ImageI32& dense_labels, int region_count, const std::vector<bool>& keep, bool outlines)
{
    if (!keep.empty() && keep.size() != static_cast<std::size_t>(region_count) + 1)
        throw InvalidArgument("label_faces: keep must have one entry per region id 0.." + std::to_string(region_count));
    const int w = dense_labels.width(), h = dense_labels.height();
    const std::size_t n = dense_labels.plane_size();
    const std::int32_t* l = dense_labels.data().data();
    FaceMap out{ImageI32(w, h, 1, -1), {}};
    std::int32_t* f = out.faces.data().data();
    // Face r - 1 is region r (kept or not, so that face ids do not depend on the selection).
    out.region.resize(static_cast<std::size_t>(region_count));
    for (int r = 1; r <= region_count; ++r) out.region[static_cast<std::size_t>(r - 1)] = r;
    for (std::size_t p = 0; p < n; ++p)
        if (l[p] > 0 && (keep.empty() || keep[static_cast<std::size_t>(l[p])])) f[p] = l[p] - 1;

    std::vector<bool> outline_in;
    if (!keep.empty() && outlines) outline_in = fragment_outline(dense_labels, keep);
    if (!keep.empty() && !outlines) return out;
    std::vector<int> queue;
    for (std::size_t start = 0; start < n; ++start) {
        if (l[start] != 0 || f[start] != -1 || (!outline_in.empty() && !outline_in[start])) continue;
        const auto id = static_cast<std::int32_t>(out.region.size());
        out.region.push_back(0);
        f[start] = id;
        queue.assign(1, static_cast<int>(start));
        for (std::size_t i = 0; i < queue.size(); ++i) {
            const int p = queue[i], x = p % w, y = p / w;
            auto visit = [&](int q) {
                const auto uq = static_cast<std::size_t>(q);
                if (l[q] == 0 && f[q] == -1 && (outline_in.empty() || outline_in[uq])) {
                    f[q] = id;
                    queue.push_back(q);
                }
            };
            if (x > 0) visit(p - 1);
            if (x + 1 < w) visit(p + 1);
            if (y > 0) visit(p - w);
            if (y + 1 < h) visit(p + w);
        }
    }
    return out;
}

}  // namespace celkit::vector
