// The flat-painted frame of a scene (before shading): each label's colour, or its texture sampled
// flat in image space, multiplied by the line art; transparent labels leave the paper (the line art
// itself) as it is.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"

namespace celkit::paint {

// lineart: grey (1 channel) or RGB(A) in [0, 1]; labels: indices into scene.labels; textures: one per
// label (empty for non-texture labels), RGB(A) or grey. A texture pixel (u, v) lies at image point
// offset + scale * R(rotation) (u, v); it repeats. Returns RGB.
ImageF render_flat(const ImageF& lineart, const ImageI32& labels, const std::vector<Label>& scene_labels,
                   const std::vector<ImageF>& textures);

}  // namespace celkit::paint
