// Faces of vectorization (vector/faces.hpp): regions, outline components and fragment masks.

#include "celkit/vector/faces.hpp"

namespace celkit::vector {

FaceMap label_faces(const ImageI32& dense_labels, int region_count, const std::vector<bool>& keep,
                    const ImageU8* outline_mask)
{
    if (!keep.empty() && keep.size() != static_cast<std::size_t>(region_count) + 1)
        throw InvalidArgument("label_faces: keep must have one entry per region id 0.." + std::to_string(region_count));
    if (outline_mask && (outline_mask->width() != dense_labels.width() || outline_mask->height() != dense_labels.height()))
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
    std::vector<int> queue;
    for (std::size_t start = 0; start < n; ++start) {
        if (l[start] != 0 || f[start] != -1 || (kept && !kept[start])) continue;
        const auto id = static_cast<std::int32_t>(out.region.size());
        out.region.push_back(0);
        f[start] = id;
        queue.assign(1, static_cast<int>(start));
        for (std::size_t i = 0; i < queue.size(); ++i) {
            const int p = queue[i], x = p % w, y = p / w;
            auto visit = [&](int q) {
                if (l[q] == 0 && f[q] == -1 && (!kept || kept[q])) {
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
