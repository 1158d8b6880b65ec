// Faces of vectorization (vector/boundary.hpp) from a segmentation: each region is one face, and the
// outline area (dense label 0) is split into its 4-connected components, each a filled shape of its
// own. A fragment (a set of kept regions) keeps those regions and the outline pixels of its mask (the
// dense mask of segment::extract_fragment, so a vector fragment is cut exactly as the raster one).
// Outline components by union-find over row runs (no recursion, no per-pixel queue). The outline is
// one shape where it is 8-connected: each diagonal step is closed by one more pixel. Specks, outline
// components too small to see (potrace's turdsize), join the face they touch most. Specks, outline
// components too small to see (potrace's turdsize), join the face they touch most.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"

namespace celkit::vector {

struct FaceMap {
    ImageI32 faces;           // dense: face id >= 0, -1 void
    std::vector<int> region;  // per face: region id (>= 1), or 0 for an outline shape
};

// dense_labels: 0 outline, regions 1..region_count. keep: empty = every region; else indexed by
// region id (size region_count + 1). outline_mask (with keep; dense, may be null = no outline): the
// outline pixels the fragment keeps are those where it is non-zero. max_speck: outline components of
// at most this many pixels are specks (0: none).
FaceMap label_faces(const ImageI32& dense_labels, int region_count, const std::vector<bool>& keep,
                    const ImageU8* outline_mask, long max_speck = 0);

}  // namespace celkit::vector
