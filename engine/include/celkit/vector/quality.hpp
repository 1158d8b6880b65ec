// Quality measure of vectorization (issue 10): the shapes rasterized back at input size
// (vector/raster.hpp) and compared with the input frame.
#pragma once

#include <vector>

#include "celkit/vector/raster.hpp"
#include "celkit/vector/vectorize.hpp"

namespace celkit::vector {

// The shapes as the rasterizer's paths, in paint order (evenodd, as written to SVG); outlines_only:
// just the outline layer.
std::vector<FilledPath> filled_paths(const VectorImage& v, bool outlines_only = false);

struct Quality {
    double raster_error = 0.0;  // fraction of pixels with a channel off by more than the threshold
    long gap_pixels = 0;        // pixels not fully covered by the paths (0 by construction for a whole frame)
};
// threshold: 0.15 by default, beyond noise and the anti-aliasing of a well-placed edge.
Quality measure_quality(const VectorImage& v, const ImageF& image, float threshold = 0.15f,
                        const RasterParams& params = {});

}  // namespace celkit::vector
