// Colour encoding. celkit renders in scene-linear light with Rec.709 / sRGB primaries: images read from
// PNG or JPEG are sRGB-encoded and decoded on input (io::linear_pixels), label and gradient colours of a
// scene ("#rrggbb") are sRGB-encoded and decoded where the renderer takes them, and PNG outputs are
// encoded again; EXR and PFM hold linear values and are read and written as stored. Alpha is never
// encoded. The transfer function is IEC 61966-2-1's piecewise curve (a linear toe below 0.04045 encoded /
// 0.0031308 linear), so an 8-bit value decoded and encoded comes back to the same byte.
#pragma once

#include <array>

#include "celkit/core/image.hpp"

namespace celkit {

float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);
std::array<float, 3> srgb_to_linear(const std::array<float, 3>& encoded);

// The colour channels of an image decoded or encoded: all of a 1- or 3-channel image, all but the
// last (alpha) of a 2- or 4-channel one.
ImageF srgb_to_linear(ImageF encoded);
ImageF linear_to_srgb(ImageF linear);

}  // namespace celkit
