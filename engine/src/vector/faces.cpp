// Faces of vectorization (vector/faces.hpp): regions, outline components and fragment masks.

#include <algorithm>

#include "celkit/vector/faces.hpp"

namespace celkit::vector {

FaceMap label_faces(const ImageI32& dense_labels, int region_count, const std::vector<bool>& keep,
                    const ImageU8* outline_mask)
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
        const std::size_t first = runs.size();
        for (int x = 0; x < w;) {
            if (row[x] != 0 || (krow && !krow[x])) {
                ++x;
                continue;
            }
            const int x0 = x;
            while (x < w && row[x] == 0 && (!krow || krow[x])) ++x;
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
    std::vector<std::int32_t> face(runs.size(), -1);
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto root = static_cast<std::size_t>(find(static_cast<int>(i)));
        if (face[root] < 0) {
            face[root] = static_cast<std::int32_t>(out.region.size());
            out.region.push_back(0);
        }
        const Run& r = runs[i];
        std::fill(f + static_cast<std::size_t>(r.y) * w + r.x0, f + static_cast<std::size_t>(r.y) * w + r.x1,
                  face[root]);
    }
    return out;
}

}  // namespace celkit::vector
