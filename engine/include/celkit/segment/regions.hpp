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

// Outline trimming (after labelling, before the input-resolution map): where a thin outline separates
// a light area from a dark one, the light side's LoG lobe reaches across the line, so the LoG-negative
// area (and the outline) runs on into the dark area. The true edge of a stroke is where the intensity
// is halfway between ink and paint (also the sub-pixel edge of an anti-aliased stroke): outline pixels
// at least halfway from `ink` to the mean dense intensity of an adjacent region are given to that
// region, growing from the regions inward (the nearest region first), at most max_distance dense pixels
// deep. A region whose mean is within min_gap of the ink (a black fill) cannot be told from the ink by
// intensity: it takes any outline pixel within max_distance, the LoG-negative band along its own edge
// (about 3 sigma wide) that detection made outline. (A halfway level at the ink itself let a black
// region flood every outline of the image.) Regions only gain pixels, so none merge.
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
