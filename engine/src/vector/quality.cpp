// Quality measure of vectorization (vector/quality.hpp).
#include "celkit/vector/quality.hpp"

namespace celkit::vector {

std::vector<FilledPath> filled_paths(const VectorImage& v, bool outlines_only)
{
    std::vector<FilledPath> out;
    for (const Shape& s : v.shapes)
        if (!outlines_only || s.layer == Layer::outline) out.push_back({subpaths(v, s), s.colour, FillRule::evenodd});
    return out;
}

Quality measure_quality(const VectorImage& v, const ImageF& image, float threshold, const RasterParams& params)
{
    const Raster r = rasterize(filled_paths(v), v.width, v.height, params);
    return {raster_error(r.colour, image, threshold), r.gap_pixels};
}

}  // namespace celkit::vector
