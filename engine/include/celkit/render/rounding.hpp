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

// Identity coordinates: (x + 0.5, y + 0.5) per pixel, 2 channels.
ImageF identity_coords(int width, int height);

// Per region: its inradius in pixels (largest Euclidean distance from a pixel of the region to the
// nearest pixel of another region; the image border does not count), at least 1.
std::vector<float> region_inradius(const DepthLayers& layers);

// The 2-channel (u, v) problem over the regions of texture labels (others outside); normals from
// complete_normals(). Empty kind image (0x0) when no texture region needs it (strength 0 or no texture).
ops::LaplaceProblem rounding_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels,
                                     const ImageF& normals, float strength);

}  // namespace celkit::render
