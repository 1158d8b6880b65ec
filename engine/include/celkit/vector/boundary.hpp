// Boundary extraction of vectorization (Sykora et al., "Sketching Cartoons by Example", 2005, section
// 2.6) on the super-resolved region map. Boundaries run along crack edges (the lattice of pixel
// corners), so two neighbouring areas are separated by one sequence of lattice vertices that both can
// use: every boundary is traced once, as a chain with one face on each side. Junctions (three or more
// faces meeting at a vertex, or two faces touching diagonally) are the chains' fixed end points.
// Iterative scans and walks only: any image size is safe from recursion depth.
#pragma once

#include <cstdint>
#include <vector>

#include "celkit/core/image.hpp"

namespace celkit::vector {

// Faces: the areas that become filled paths. -1 (void) is the outside of the image and every pixel
// left out of the drawing (a fragment's surroundings); boundaries between void pixels are not traced.
struct LatticePoint {
    std::int32_t x = 0, y = 0;  // pixel corner: (0,0) the top-left corner of pixel (0,0)
};
inline bool operator==(LatticePoint a, LatticePoint b)
{
    return a.x == b.x && a.y == b.y;
}

struct CrackChain {
    int left = -1, right = -1;           // faces on the left / right walking forward (y down, as on screen)
    bool closed = false;                 // a loop without junctions: vertices.front() == vertices.back()
    std::vector<LatticePoint> vertices;  // >= 2; consecutive ones one crack apart
    // Indices of the image corners among the vertices: fixed points of the fit like junctions, so the
    // border stays the image rectangle (no gap at a corner between paper and the outside).
    std::vector<std::int32_t> pinned;
};

// Every boundary between unequal faces of `faces` (>= 0 faces, -1 void), each once. Open chains run
// from junction to junction; the remaining boundaries are closed loops.
std::vector<CrackChain> trace_boundaries(const ImageI32& faces);

}  // namespace celkit::vector
