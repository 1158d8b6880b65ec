// Faces of vectorization (vector/faces.hpp): regions, outline components and fragment masks.

#include <algorithm>

#include "celkit/vector/faces.hpp"

namespace celkit::vector {

FaceMap label_faces(const ImageI32& dense_labels, int region_count, const std::vector<bool>& keep,
                    const ImageU8* outline_mask, long max_speck)
{
    if (!keep.empty() && keep.size() != static_cast<std::size_t>(region_count) + 1)
        throw InvalidArgument("label_faces: keep must have one entry per region id 0.." + std::to_string(region_count));
    if (outline_mask &&
        (outline_mask->width() != dense_labels.width() || outline_mask->height() != dense_labels.height()))
        throw InvalidArgument("label_faces: the fragment mask is not the size of the dense labels");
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

    if (!keep.empty() && !outline_mask) return out;
    const std::uint8_t* kept = keep.empty() ? nullptr : outline_mask->data().data();
    // The outline is one shape where it is 8-connected: a diagonal step (two outline pixels touching
    // at a corner only) is closed by one of the block's other two pixels, the upper one where it may
    // join (a kept region's pixel, or any in a whole frame). Otherwise a thin line of diagonal steps
    // would be a string of one- and two-pixel shapes.
    constexpr std::int32_t joined = -2;
    auto outline_at = [&](std::size_t p) { return l[p] == 0 && (!kept || kept[p]); };
    for (int y = 0; y + 1 < h; ++y)
        for (int x = 0; x + 1 < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x, q = p + static_cast<std::size_t>(w);
            const bool a = outline_at(p), b = outline_at(p + 1), c = outline_at(q), d = outline_at(q + 1);
            if (a == b || a == c || b != c || a != d) continue;  // not a checkerboard
            const std::size_t upper = a ? p + 1 : p, lower = a ? q : q + 1;
            auto may_join = [&](std::size_t i) { return keep.empty() || f[i] >= 0 || f[i] == joined; };
            if (may_join(upper))
                f[upper] = joined;
            else if (may_join(lower))
                f[lower] = joined;
        }
    // Outline components by union-find over the row runs of outline pixels (4-connected: runs of
    // consecutive rows that share a column), numbered in raster order of their first pixel.
    struct Run {
        int y, x0, x1;  // pixels [x0, x1) of row y
    };
    std::vector<Run> runs;
    std::vector<int> parent;
    auto find = [&](int i) {
        while (parent[static_cast<std::size_t>(i)] != i) {
            const int up = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
            parent[static_cast<std::size_t>(i)] = up;  // path halving
            i = up;
        }
        return i;
    };
    std::size_t above = 0, above_end = 0;  // runs of the row above
    for (int y = 0; y < h; ++y) {
        const std::int32_t* row = l + static_cast<std::size_t>(y) * w;
        const std::uint8_t* krow = kept ? kept + static_cast<std::size_t>(y) * w : nullptr;
        const std::int32_t* frow = f + static_cast<std::size_t>(y) * w;
        auto in = [&](int x) { return (row[x] == 0 && (!krow || krow[x])) || frow[x] == joined; };
        const std::size_t first = runs.size();
        for (int x = 0; x < w;) {
            if (!in(x)) {
                ++x;
                continue;
            }
            const int x0 = x;
            while (x < w && in(x)) ++x;
            const int id = static_cast<int>(runs.size());
            runs.push_back({y, x0, x});
            parent.push_back(id);
            while (above < above_end && runs[above].x1 <= x0) ++above;
            for (std::size_t a = above; a < above_end && runs[a].x0 < x; ++a) {
                const int ra = find(static_cast<int>(a)), rb = find(id);
                if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
            }
        }
        above = first;
        above_end = runs.size();
    }
    // Specks: components of at most max_speck pixels join the face they touch most (4-neighbours; void
    // where they touch none). Their runs vote before any outline face is numbered.
    std::vector<long> area(runs.size(), 0);
    for (std::size_t i = 0; i < runs.size(); ++i)
        area[static_cast<std::size_t>(find(static_cast<int>(i)))] += runs[i].x1 - runs[i].x0;
    std::vector<std::int32_t> face(runs.size(), -1);
    std::vector<std::vector<std::pair<std::int32_t, int>>> votes(runs.size());
    auto vote = [&](std::size_t root, std::int32_t g) {
        if (g < 0) return;
        auto& v = votes[root];
        auto it = std::find_if(v.begin(), v.end(), [g](const auto& e) { return e.first == g; });
        if (it == v.end())
            v.push_back({g, 1});
        else
            ++it->second;
    };
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto root = static_cast<std::size_t>(find(static_cast<int>(i)));
        if (area[root] > max_speck) continue;
        const Run& r = runs[i];
        const std::int32_t* row = f + static_cast<std::size_t>(r.y) * w;
        if (r.x0 > 0) vote(root, row[r.x0 - 1]);
        if (r.x1 < w) vote(root, row[r.x1]);
        for (int x = r.x0; x < r.x1; ++x) {
            if (r.y > 0) vote(root, row[x - w]);
            if (r.y + 1 < h) vote(root, row[x + w]);
        }
    }
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto root = static_cast<std::size_t>(find(static_cast<int>(i)));
        if (area[root] <= max_speck) {
            std::pair<std::int32_t, int> best{-1, 0};  // most votes; ties to the lower face id
            for (const auto& e : votes[root])
                if (e.second > best.second || (e.second == best.second && e.first < best.first)) best = e;
            face[root] = best.first;
        } else if (face[root] < 0) {
            face[root] = static_cast<std::int32_t>(out.region.size());
            out.region.push_back(0);
        }
    }
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const Run& r = runs[i];
        std::fill(f + static_cast<std::size_t>(r.y) * w + r.x0, f + static_cast<std::size_t>(r.y) * w + r.x1,
                  face[static_cast<std::size_t>(find(static_cast<int>(i)))]);
    }
    return out;
}

}  // namespace celkit::vector
