// Region labelling of segmentation (Sykora et al. 2005, section 2.2): the 4-connected components of the
// non-outline pixels of the dense grid, and the label map at input resolution. Sequential queue walks
// on the CPU (a breadth-first fill with an explicit queue: no recursion, so any image size is safe).
#pragma once

#include "celkit/core/image.hpp"

namespace celkit::segment {

// Dense labels: 0 on outline pixels, regions 1..count in raster order of their first pixel. Regions
// under min_area dense pixels (slivers between outline strokes, smaller than an input pixel at 4x)
// join the outline.
struct DenseRegions {
    ImageI32 labels;
    int count = 0;
};
DenseRegions label_regions(const ImageU8& outline, int min_area);

// Stroke cores (after labelling, before trimming): a stroke wider than the LoG's negative band (which
// reaches about 3 sigma into the ink from each edge) is detected as two outline bands with a dark region
// between them, its core. Line ink is told from a dark fill by width, as an artist would: dark ink is
// every outline or ink-coloured region pixel darker than halfway from ink to paper (ink-coloured: the
// region's mean intensity is within ink_gap * (paper - ink) of the ink), and its wide part is its
// morphological opening by a disk of diameter max_width (the pixels some disk of that size inside the
// ink covers). An ink-coloured region with less than a fifth of its pixels in the wide part is line
// ink and joins the outline (a core's wide part is only where thick strokes cross); one with more stays
// a region whole (a thin ring beside a pupil, a tip of hair, stay with their fill). So a stroke up to
// max_width wide is outline from edge to edge, a black area wider than any stroke (hair, a shoe, a
// penguin's body) stays a region, and ink dots no wider than a stroke are outline, as in line art.
// A dark fill beside a stroke that is not ink-coloured (dark brown) is not part of the ink.
// Distances are 3-4 chamfer distances on the dense grid (within 8% of Euclidean). Returns the number
// of regions merged; their ids stay unused (downsample_regions renumbers).
struct StrokeCoreParams {
    float max_width = 17.0f;  // input pixels: strokes to 16 px, and 1 px for anti-aliasing and chamfer rounding
    float ink_gap = 0.15f;    // share of the ink-to-paper contrast
};
int merge_stroke_cores(DenseRegions& regions, const ImageF& intensity, float ink, float paper, int supersample,
                       const StrokeCoreParams& params = {});

// Outline trimming (after labelling, before the input-resolution map): where a thin outline separates
// a light area from a dark one, the light side's LoG lobe reaches across the line, so the LoG-negative
// area (and the outline) runs on into the dark area. The true edge of a stroke is where the intensity
// is halfway between ink and paint (also the sub-pixel edge of an anti-aliased stroke): outline pixels
// at least halfway from `ink` to the mean dense intensity of an adjacent region are given to that
// region, growing from the regions inward (the nearest region first), at most max_distance dense pixels
// deep. A region whose mean is within min_gap of the ink (a black fill) cannot be told from the ink by
// intensity: it takes any outline pixel within max_distance of its own pixels, the LoG-negative band
// along its own edge (about 3 sigma wide) that detection made outline. (A halfway level at the ink
// itself let a black region flood every outline of the image; so did a depth counted from the nearest
// region of any kind, which every pixel of a line network is near.) Regions only gain pixels, so none
// merge.
void trim_outlines(DenseRegions& regions, const ImageF& intensity, float ink, int max_distance, float min_gap = 0.05f);

// Input-resolution labels: each input pixel takes the most frequent dense label of its
// supersample x supersample block (outline 0 included; ties to the smaller label). Regions that win no
// input pixel are dropped (their dense pixels become outline too) and ids are renumbered 1..count in
// raster order, in both maps.
struct Regions {
    ImageI32 dense;   // supersample * input size
    ImageI32 labels;  // input size
    int count = 0;
};
Regions downsample_regions(DenseRegions dense, int supersample);

}  // namespace celkit::segment
