// Colour boundaries without lines (Sykora et al. 2005, section 2.3: "independent colour clustering for
// each inhomogeneous region"): where two areas of a region meet in a colour step and no outline
// separates them (a face and a bow painted edge to edge, a body on the page without a contour), the
// region is split along the step. CPU, after the input-resolution label map (segment/regions.hpp).
//
// 1. Colour edges: a pixel is on an edge when the mean colours of its region's pixels in the 2 x 3
//    blocks on its two sides (left and right, or above and below; at least two on each side, so the
//    edge runs up to the outline) differ by at least edge_delta_e
//    (CIE76; default the mean-shift bandwidth: colours the clustering keeps apart). A step, even
//    anti-aliased over a pixel, differs by its whole height; a smooth gradient by a little, so it stays
//    one region; the block means keep pixel noise (a few delta E) far below the limit.
// 2. The region's pixels off the edges form 4-connected parts; parts of at least min_area input pixels
//    are kept, a part's area counting the edge pixels of its region nearer to it than to any other
//    part (the edge band would otherwise take a small part's rim: an eye's white). Smaller ones are texture, shading or noise, not parts of a character: a two-tone texture
//    of small blobs keeps its region whole.
// 3. With two or more kept parts, every pixel of the region goes to the part nearest to it within the
//    region (breadth-first from the parts, so the new boundary runs along the middle of the edge), and
//    the dense map follows its input pixels. Nothing becomes outline: the parts touch.
//
// Regions are renumbered in raster order of the input map (as downsample_regions does).
#pragma once

#include "celkit/core/image.hpp"
#include "celkit/segment/regions.hpp"

namespace celkit::segment {

struct ColourSplitParams {
    bool enabled = true;
    float edge_delta_e = 8.0f;  // CIELab units
    int min_area = 256;         // input pixels: a part of 16 x 16 px
};

// lab: to_lab of the segmented image (input size). Returns the number of regions added.
int split_colour_regions(Regions& regions, const ImageF& lab, int supersample, const ColourSplitParams& params = {});

}  // namespace celkit::segment
