// The sample's tileable RGB textures (every pattern's period divides the tile), fixed-seed.
#pragma once

#include "celkit/core/image.hpp"

namespace celkit::sample {

ImageF cloth_texture();
ImageF noise_texture();
ImageF stripes_texture();
ImageF dots_texture();

}  // namespace celkit::sample
