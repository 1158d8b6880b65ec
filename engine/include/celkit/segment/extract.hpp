// Fragment extraction (Sykora, Buriánek, Žára, "Sketching Cartoons by Example", 2005, section 2.5):
// selected regions (segment/select.hpp) plus the outline around them, cut out at sub-pixel accuracy on
// the dense (supersampled) grid of the segmentation.
//
// Outlines lie between regions, so which outline pixels belong to a fragment is decided by two exact
// Euclidean distance fields on the dense grid (ops/distance.hpp, on the chosen backend): D_sel to the
// selected regions' pixels and D_rest to the other regions' pixels (background included).
//  1. Outline pixels with D_sel < D_rest are closer to the selection: they belong to it.
//  2. Outline pixels where the two fields meet (|D_sel - D_rest| <= 1: the medial axis of the outline
//     between the selection and its neighbours, the page included) lie mid-line: D_rest there is half
//     the line's thickness at that point.
//  3. Each medial pixel adds the outline pixels within D_rest of it: the disk reaches both edges of the
//     line and no other region, so the fragment keeps its whole outline where it borders a neighbour,
//     at the line's own local thickness (a 2 px contour and a 16 px silhouette in one drawing; one
//     thickness for the whole fragment cut the thick lines in half). Outline pixels within the median
//     thickness t of the selection are added too, for the junctions no medial pixel reaches.
// outline_thickness reports t, the median over the medial axis of D_sel + D_rest.
// Neighbours' region pixels are never part of a fragment.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/segment/segment.hpp"

namespace celkit::segment {

struct Fragment {
    std::vector<int> regions;      // the selected region ids, ascending
    ImageU8 dense_mask;            // supersample x input size: 1 = in the fragment
    float outline_thickness = 0;   // input pixels: median over the medial axis (0 when no outline meets it)
    int medial_pixels = 0;         // dense medial-axis samples behind the median
};

// `regions`: ids in 1..s.regions.size() (any order, duplicates ignored), at least one.
Fragment extract_fragment(const Segmentation& s, const std::vector<int>& regions, const ops::Exec& exec);

// The fragment as a straight-alpha RGBA image of the input's colours (composited over white like the
// segmentation's input), transparent outside. scale 1: input size, alpha = the share of the pixel's
// dense sub-pixels in the fragment (anti-aliased edges). scale = s.supersample: the dense grid, colours
// bilinearly upsampled, alpha 0 or 1. `image` is the segmented image (1-4 channels).
ImageF fragment_image(const ImageF& image, const Segmentation& s, const Fragment& f, int scale);
// The dense form (scale = s.supersample) of the input-pixel box [x0, x1) x [y0, y1) only: equal to that
// crop of fragment_image(..., s.supersample) (premultiplied too, its alpha being 0 or 1), without the
// whole dense image (compose draws a fragment from its bounds).
ImageF dense_fragment_crop(const ImageF& image, const Segmentation& s, const Fragment& f, int x0, int y0, int x1, int y1);

// The fragment's region map at scale 1 or s.supersample: the region id of each fragment pixel,
// fragment_outline_id on its outline pixels, 0 outside (at scale 1 a pixel is in the fragment when at
// least half of it is, and takes the most frequent id of its sub-pixels in the fragment).
inline constexpr int fragment_outline_id = 65535;
ImageI32 fragment_regions(const Segmentation& s, const Fragment& f, int scale);

}  // namespace celkit::segment
