// 1D convolutions along rows and columns with clamp-to-edge borders: the building blocks of the CPU
// reference filters. Taps are summed in the same order as the shaders (k = 0 .. 2r).
#pragma once

#include <span>

#include "celkit/core/image.hpp"

namespace celkit::ops::detail {

ImageF convolve_rows(const ImageF& image, std::span<const float> weights);
ImageF convolve_cols(const ImageF& image, std::span<const float> weights);

}  // namespace celkit::ops::detail
