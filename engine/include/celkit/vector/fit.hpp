// Curve fitting of vectorization (Sykora et al. 2005, section 2.6): a crack chain (vector/boundary.hpp)
// becomes piecewise cubic Bezier curves.
//
// 1. Corners: the turn at a lattice vertex is the angle between the chords to the vertices
//    `corner_window` before and after it; a local maximum of the turn above `corner_angle` is a
//    corner. Corners and the chain's ends (junctions) are fixed points, kept exactly.
// 2. Between fixed points the staircase of the lattice is replaced by the midpoints of its cracks,
//    low-passed by `smoothing` [1 2 1] passes, twiced (S p + S (p - S p)) so that curves do not
//    shrink, and fewer on short runs so that small dots keep their size. Corners and ends stay.
//    The staircase is noise at the scale of the dense pixel; the low-pass is what lets a tight
//    tolerance follow the shape instead of the steps.
// 3. Schneider's algorithm ("An algorithm for automatically fitting digitized curves", Graphics Gems,
//    1990) on each run: least-squares cubic, Newton reparameterisation, split at the point of maximum
//    error with one tangent shared by both halves (G1), taken from the points one input pixel
//    either side.
//    Handles at fixed points are free (no neighbour shares their tangent). Runs whose points lie
//    within the tolerance of their chord (and whose tangents, where set by a split, agree with it)
//    become straight pieces; so do runs no cubic fits that are digital straight edges (points within
//    the tolerance of their principal axis, the lattice-vertex ends and their neighbours within the
//    digitization band plus the tolerance). A last pass joins neighbouring pieces whose union fits with the pair's
//    outer tangents (potrace's curve optimisation). An explicit stack replaces the recursion.
#pragma once

#include <vector>

#include "celkit/vector/boundary.hpp"
#include "celkit/vector/geometry.hpp"

namespace celkit::vector {

struct FitParams {
    double tolerance = 0.0625;    // input pixels: largest distance of a boundary point from its curve (1/4 of a 4x pixel)
    double corner_angle = 50.0;   // degrees
    double corner_window = 1.25;  // input pixels of boundary on each side of a vertex
    int smoothing = 48;           // low-pass passes, in lattice points (the same on a 1x grid: measured better)
};

// The pieces of one chain in input pixels (lattice coordinates / scale, scale = supersample), each
// coordinate rounded to 1/1000 pixel so that a writer with three decimals reproduces them exactly.
// Open chains run from vertices.front() to vertices.back(); closed ones start at a corner if they
// have one. corners (optional): the number of corners found.
std::vector<Bezier> fit_chain(const CrackChain& chain, int scale, const FitParams& params, int* corners = nullptr);

// Rounds to the 1/1000 grid of fit_chain.
inline double round_coordinate(double v)
{
    return std::round(v * 1000.0) / 1000.0;
}

}  // namespace celkit::vector
