// SVG 1.1 output of vectorization: one <path> per shape in <g id="background">, <g id="foreground">
// and <g id="outlines"> (paint order), fills in the shapes' colours, viewBox in input pixels.
// Coordinates are written with three decimals, the grid fit_chain rounds to, so a reader gets back
// exactly the curves that were rasterized and measured.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "celkit/vector/vectorize.hpp"

namespace celkit::vector {

std::string to_svg(const VectorImage& v);

// A composition (compose/composition.hpp): a background rectangle, then each image's shapes in order
// (later on top), each image in its own <g id="fragment-N"> with its layers inside; viewBox width x height.
std::string to_svg(const std::vector<VectorImage>& fragments, int width, int height,
                   const std::array<float, 3>& background);

}  // namespace celkit::vector
