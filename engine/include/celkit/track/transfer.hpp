// Carrying the artist's work from frame k to frame k+1 along a registration's deformation W (TexToons
// sections 3.1-3.2): scribble and depth points moved (points that fall outside the frame or off the
// registered area dropped), and the texture coordinates T_k pushed forward, T_{k+1}(W(p)) = T_k(p),
// with the pixels that nothing covers (a region that appeared or grew) filled by extrapolation.
//
// deformation: 2 channels, for each pixel p of frame k the position in frame k+1 of p's centre
// (p + 0.5), in pixel coordinates; NaN where p was not registered.
#pragma once

#include <optional>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::track {

// W at a point (bilinear among the registered pixels around it); nullopt when none of them is.
std::optional<ScenePoint> move_point(const ImageF& deformation, ScenePoint p);

// Points moved by W; points that W does not cover or that land outside width x height are dropped,
// and so are scribbles left without points.
std::vector<Scribble> transfer_scribbles(const std::vector<Scribble>& scribbles, const ImageF& deformation, int width,
                                         int height);
// Constraints moved by W; a front/back pair that loses a point, or an "equal" left with fewer than
// two points, is dropped.
std::vector<DepthConstraint> transfer_depth(const std::vector<DepthConstraint>& depth, const ImageF& deformation,
                                            int width, int height);

struct CoordTransfer {
    ImageF coords;   // 2 channels: frame-1 coordinates where covered (0 elsewhere)
    ImageU8 covered;  // 1 where a pushed-forward coordinate landed
};

// Pushes the coordinates of textured pixels forward: every textured pixel p of frame k splats, to the
// four pixel centres c around W(p) that carry the same label in frame k+1, the first-order value
// T_k(p) + J_T J_W^-1 (c - W(p)) with bilinear weights; a pixel is covered when the weights reaching
// it sum to at least 0.25.
CoordTransfer push_coords(const ImageF& coords, const ImageI32& labels, const ImageF& deformation,
                          const ImageI32& next_labels, const std::vector<Label>& scene_labels);

enum class Extrapolation { harmonic, thin_plate };

// Coordinates for every pixel of frame k+1: covered pixels keep theirs; uncovered pixels of textured
// regions are extrapolated inside their region (harmonic: the Laplace solve of the offset T(x) - x with
// the covered pixels as Dirichlet data, on exec's backend, so a translation is kept exactly; thin_plate: a thin-plate spline through a subsample of the
// region's covered pixels, CPU); regions with no covered pixel (newly appeared) and untextured pixels
// get the identity of frame k+1 (their own pixel centres).
ImageF complete_coords(const CoordTransfer& transfer, const ImageI32& next_labels, const std::vector<Label>& scene_labels,
                       Extrapolation method, const ops::Exec& exec);

}  // namespace celkit::track
