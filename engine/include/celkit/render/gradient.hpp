// Colour gradients (TexToons section 3.3): a colour label with control points ("gradient" in the scene)
// is painted with the harmonic interpolation of the stops' colours inside each of its regions that
// holds a stop: Dirichlet at the stops' pixels, Neumann at the region's border (edges to other regions
// cut), so the gradient follows the region's shape. Regions of the label without a stop keep its flat
// colour.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/laplace.hpp"
#include "celkit/render/depth.hpp"

namespace celkit::render {

// The 3-channel problem over the regions holding a stop (every other pixel outside); a 0x0 problem
// when no label has a gradient. InvalidArgument naming the stop (`labels[1].gradient[0].point: ...`)
// when a stop lies outside the image or on another label.
ops::LaplaceProblem gradient_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels);

// Base colours (4 channels, alpha 1) of the gradient labels' pixels: the solved gradient inside the
// problem's domain, the flat colour elsewhere on those labels; 0 on other labels.
ImageF gradient_base(const DepthLayers& layers, const std::vector<Label>& scene_labels, const ops::LaplaceProblem& problem,
                     const ImageF& solution);

}  // namespace celkit::render
