// Texture rounding (TexToons section 4.2): texture coordinates that compress toward a region's
// silhouette like on a curved surface. A height field h = strength * R * nz (R: the region's inradius,
// the largest distance from its boundary, so strength 1 makes a shape about as tall as it is wide and
// the effect does not depend on the drawing's resolution) gives the edge weights
// w_ij = 1 / sqrt(1 + (h_i - h_j)^2); the coordinates (u, v) solve the inhomogeneous Laplace equation
// div(w grad u) = 0 inside each textured region, Dirichlet at its boundary pixels (a 4-neighbour in
// another region) with the flat coordinates, the pixel centres (x + 0.5, y + 0.5). Where h is steep the
// weights are small and u changes fast: more texels per pixel near the rim. Strength 0 leaves the
// identity. The rounded coordinates are then looked up in the region's own coordinates (identity on
// frame 1), and the label's scale/rotation/offset maps them to texels.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/laplace.hpp"
#include "celkit/render/depth.hpp"

namespace celkit::render {

// Per region: its inradius in pixels (largest Euclidean distance from a pixel of the region to the
// nearest pixel of another region; the image border does not count), at least 1.
std::vector<float> region_inradius(const DepthLayers& layers);

// The rounding solve before its weights, from the labels alone: the 2-channel (u, v) problem over the
// regions of texture labels (others outside; boundary pixels Dirichlet with the flat coordinates), its
// weights only marking the edges inside a region (1) and across (0), and per pixel the height scale
// strength * inradius of its region (0 outside texture regions), so h = scale * nz. Empty (0x0) when
// no texture region needs it (strength 0 or no texture).
struct RoundingDomain {
    ops::LaplaceProblem problem;
    ImageF scale;
};
RoundingDomain rounding_domain(const DepthLayers& layers, const std::vector<Label>& scene_labels, float strength);

// The edge weights w_ij = 1 / sqrt(1 + (h_i - h_j)^2) on the domain's edges (0 elsewhere); normals from
// complete_normals(). The CPU reference of shaders/rounding_weights.comp.
ImageF rounding_weights(const RoundingDomain& domain, const ImageF& normals);

// rounding_domain() with rounding_weights(): the whole problem.
ops::LaplaceProblem rounding_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels,
                                     const ImageF& normals, float strength);

// The uv pass: in texture labels the rounded position r(x) looked up in `coords` (bilinear over the
// pixels around r that carry x's label, weights renormalised; x's own value when none does), elsewhere
// coords itself. `rounded` holds the rounding solution in texture labels (the identity where nothing
// was rounded). The CPU reference of shaders/compose_coords.comp.
ImageF compose_coords(const ImageF& rounded, const ImageF& coords, const ImageI32& labels,
                      const std::vector<Label>& scene_labels);

}  // namespace celkit::render
