// Vectorization of a segmented cartoon (Sykora, Burianek, Zara, "Sketching Cartoons by Example", 2005,
// section 2.6): the boundaries of the super-resolved region map (vector/faces.hpp, vector/boundary.hpp)
// are fitted once each with cubic Bezier pieces (vector/fit.hpp), and every region and outline shape
// becomes a closed path assembled from the pieces of its chains, those it shares with a neighbour
// reversed. Neighbours therefore meet along identical curves: no gaps, no overlaps.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "celkit/segment/segment.hpp"
#include "celkit/vector/fit.hpp"

namespace celkit::vector {

enum class Layer { background, foreground, outline };  // paint order
const char* layer_name(Layer l);                       // "background" | "foreground" | "outlines"

struct VectorParams {
    FitParams fit;
    std::array<float, 3> outline_colour{0.0f, 0.0f, 0.0f};  // sRGB [0,1]; see outline_colour()
    std::vector<int> regions;  // a fragment: the region ids to keep (empty: the whole image)
    // A fragment's outline: the dense mask of segment::extract_fragment for those regions (its outline
    // pixels are kept); null: the regions alone.
    const ImageU8* fragment_mask = nullptr;
    // Outline specks of at most this area (input pixels) join the area around them: 1/8 px changes no
    // pixel's coverage by more than 1/8, below what the raster error counts (0.15). On the 4x grid
    // that is potrace's turdsize, 2 dense pixels.
    double max_speck_area = 0.125;
};

// One fitted boundary, pieces in the traced direction: `left` on their left (y down, as on screen).
struct Chain {
    int left = -1, right = -1;  // faces
    std::vector<Bezier> pieces;
};

// A closed path of a shape: chain indices, each used forward (face on its left) or reversed.
struct ChainUse {
    int chain = 0;
    bool reversed = false;
};
using Loop = std::vector<ChainUse>;

struct Shape {
    Layer layer = Layer::foreground;
    int region = 0;  // region id, 0 for an outline shape
    std::array<float, 3> colour{};
    std::vector<Loop> loops;  // outer boundaries and holes, all oriented with the shape on the left
};

struct VectorImage {
    int width = 0, height = 0;  // input pixels (the viewBox)
    std::vector<Chain> chains;
    std::vector<Shape> shapes;  // in paint order: background, foreground, outlines
    std::vector<segment::StageTime> times;
    int corners = 0;  // corners found by the fit
};

// The whole frame or a fragment (params.regions). Throws InvalidArgument for an unknown region id.
VectorImage vectorize(const segment::Segmentation& s, const VectorParams& params);

// Median (per channel) of the input colours under the outline (input labels 0); black without any.
// image: 1-4 channels in [0,1] of the segmented frame (alpha over white paper).
std::array<float, 3> outline_colour(const segment::Segmentation& s, const ImageF& image);

// Counts as written to SVG: paths, pieces (a shared piece counts in both paths; nodes, the on-curve
// points of closed paths, equal pieces), and the pieces fitted (each shared one once).
struct VectorCounts {
    long paths = 0, segments = 0, nodes = 0, fitted = 0;
};
VectorCounts count(const VectorImage& v);

// The closed Bezier subpaths of a shape, in input pixels.
std::vector<std::vector<Bezier>> subpaths(const VectorImage& v, const Shape& shape);

}  // namespace celkit::vector
