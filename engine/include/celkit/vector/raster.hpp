// A small scanline rasterizer for filled Bezier paths: the quality measure of vectorization (draw the
// vectors back at input size and compare with the input). Each pixel holds samples x samples points;
// each point takes the colour of the last path (in paint order) that covers it under its fill rule,
// the pixel their mean (anti-aliasing without conflation seams). Curves are flattened the same way
// whichever direction they are written in, so two paths sharing a curve split the samples along it
// exactly. Rows are processed one at a time: memory is the edges plus one row of samples.
#pragma once

#include <array>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/vector/geometry.hpp"

namespace celkit::vector {

enum class FillRule { nonzero, evenodd };

struct FilledPath {
    std::vector<std::vector<Bezier>> subpaths;  // each closed (the last piece ends where the first starts)
    std::array<float, 3> colour{};
    FillRule rule = FillRule::evenodd;
};

struct RasterParams {
    int samples = 4;         // per pixel and axis
    double flatness = 0.02;  // pixels: largest distance of the flattened polyline from a curve
};

struct Raster {
    ImageF colour;        // RGB; samples covered by no path count as black
    ImageF coverage;      // fraction of the pixel's samples covered by some path
    long gap_pixels = 0;  // pixels with a sample covered by no path
};
Raster rasterize(const std::vector<FilledPath>& paths, int width, int height, const RasterParams& params);

// Raster error against an image: the fraction of pixels where some channel differs by more than
// threshold. image: 1-4 channels in [0,1] (alpha over white paper).
double raster_error(const ImageF& raster_rgb, const ImageF& image, float threshold);

}  // namespace celkit::vector
