// Faces of vectorization (vector/boundary.hpp) from a segmentation: each region is one face, and the
// outline area (dense label 0) is split into its 4-connected components, each a filled shape of its
// own. A fragment (a set of kept regions) keeps those regions and the outline pixels that bound them:
// the pixels whose nearest or second-nearest region, by geodesic distance through the outline, is
// kept (the whole width of a line between a kept and a dropped region, none of a line between two
// dropped ones). Breadth-first walks with explicit queues.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"

namespace celkit::vector {

struct FaceMap {
    ImageI32 faces;           // dense: face id >= 0, -1 void
    std::vector<int> region;  // per face: region id (>= 1), or 0 for an outline shape
};

// dense_labels: 0 outline, regions 1..region_count. keep: empty = every region; else indexed by
// region id (size region_count + 1). outlines: whether a fragment keeps its bounding outline pixels.
FaceMap label_faces(const ImageI32& dense_labels, int region_count, const std::vector<bool>& keep, bool outlines);

}  // namespace celkit::vector
