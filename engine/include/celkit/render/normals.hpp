// Lumo normals (Johnston 2002, as used by TexToons section 4.1): inside every shaded (non-transparent)
// region, nx and ny solve the homogeneous Laplace equation with Dirichlet data at the region's
// silhouette, where they are the 2D outward normal of the boundary, and Neumann (a cut) where the
// neighbour is nearer, so an occluder's border leaves no false rim. nz = sqrt(max(0, 1 - nx^2 - ny^2)).
// On a disc this is exactly the hemisphere: the harmonic extension of (cos t, sin t) is (x, y) / R.
//
// Silhouette pixel of region R: a pixel with a 4-neighbour in another region that is farther (lower
// level), or at the same level but not joined to R by an "equal" constraint (two unconstrained
// neighbours both get a rim). The image border is not a silhouette (the region goes on outside).
// Outward normal there: -grad of the Gaussian-smoothed (sigma = 1.5 px) indicator of "R or nearer
// than R or equal to R" (the depth map seen from R), so the rim normal next to an occluder does not
// bend toward it.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/laplace.hpp"
#include "celkit/render/depth.hpp"

namespace celkit::render {

// 1 where a pixel is shaded (its label is not transparent), else 0.
ImageU8 shaded_mask(const DepthLayers& layers, const std::vector<Label>& scene_labels);

// The 2-channel (nx, ny) problem: transparent pixels outside, silhouette pixels Dirichlet, edges
// between regions cut (weight 0), unit weights inside a region.
ops::LaplaceProblem normal_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels);

// (nx, ny) solved -> 3-channel unit normals (nx, ny, nz); 0 at pixels that are not shaded. A normal
// within 1e-6 of unit length (|n|^2 >= kRimLength2) is on the rim, the silhouettes' Dirichlet values
// or solver rounding past them: it is normalised in the image plane with nz = 0, since
// sqrt(1 - |n|^2) there would turn a 1-ulp difference (a GPU's sqrt or division) into 3e-4.
inline constexpr float kRimLength2 = 1.0f - 1e-6f;
ImageF complete_normals(const ImageF& nxy, const ImageU8& shaded);

}  // namespace celkit::render
