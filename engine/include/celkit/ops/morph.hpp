// Feature-based image metamorphosis (Beier & Neely, "Feature-Based Image Metamorphosis", SIGGRAPH 1992)
// and affine maps, drawn "over" a canvas: the deformation pass of composition (compose/composition.hpp,
// Sketching Cartoons by Example section 2.7).
//
// A warp maps a canvas point X to the source point it shows (the inverse map, so every canvas pixel
// is filled exactly once). With feature-line pairs (P_i Q_i in the source, P'_i Q'_i on the canvas),
// per line: u = (X - P') . (Q' - P') / |Q' - P'|^2, v = (X - P') . perp(Q' - P') / |Q' - P'|,
// X_i = P + u (Q - P) + s v perp(Q - P) / |Q - P|, where perp(x, y) = (-y, x) and s the perpendicular
// scale (1: Beier-Neely, distances across a line kept in pixels; 1 / k: a fragment scaled uniformly by k
// first, the "uniform warp"). The source point is X + sum w_i (X_i - X) / sum w_i with
// w_i = (|Q' - P'|^p / (a + dist_i))^b, dist_i the distance from X to the segment P'Q'.
//   a (pixels, > 0): how tightly the warp follows the lines near them; the paper's "small" value.
//   b in [0.5, 2]: how fast a line's influence falls with distance; 2 keeps each part of a fragment
//     with its own line.
//   p in [0, 1]: how much longer lines weigh more.
//
// Sampling: each canvas pixel averages supersample^2 sub-pixel samples; each sample reads the source (a
// premultiplied RGBA image with `source_scale` pixels per source unit, e.g. a 4x fragment) bilinearly
// at pixel centres, transparent outside. The result goes over the canvas (premultiplied RGBA):
// canvas = sample + (1 - alpha) canvas. The CPU reference and the GPU pass (shaders/morph_over.comp)
// compute the same in fp32.
#pragma once

#include <array>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::ops {

using Point2 = std::array<float, 2>;

struct FeatureLinePair {
    Point2 source_p, source_q;  // in the source (P, Q)
    Point2 target_p, target_q;  // on the canvas (P', Q')
};

struct MorphParams {
    float a = 1.0f;
    float b = 2.0f;
    float p = 0.5f;
    int supersample = 4;  // samples per pixel along each axis, 1-8
};

// Canvas point -> source point.
struct InverseWarp {
    bool lines = false;  // false: the affine map
    std::array<float, 6> affine{1, 0, 0, 0, 1, 0};  // source = (m0 x + m1 y + m2, m3 x + m4 y + m5)
    std::vector<FeatureLinePair> pairs;             // lines: at least one; no zero-length line
    float perpendicular_scale = 1.0f;
};

// The map itself (also for vector paths and tests).
Point2 inverse_map(const InverseWarp& warp, const MorphParams& params, Point2 x);
// Its inverse, source -> canvas, for vector paths: exact for affine maps; for lines, Newton's method on
// inverse_map (finite-difference Jacobian) from the map with the lines' roles swapped, to 1e-3 px. Where
// the warp folds (no local inverse) the swapped-lines estimate is returned.
Point2 forward_map(const InverseWarp& warp, const MorphParams& params, Point2 source);

// source: premultiplied RGBA; canvas: premultiplied RGBA, changed in place.
void morph_over_cpu(const ImageF& source, float source_scale, const InverseWarp& warp, const MorphParams& params,
                    ImageF& canvas);
void morph_over_gpu(gpu::Recorder& rec, const gpu::GpuImage& source, float source_scale, const InverseWarp& warp,
                    const MorphParams& params, const gpu::GpuImage& canvas);

// Checks shared by both paths (InvalidArgument naming the problem).
void check_morph(int source_channels, int canvas_channels, float source_scale, const InverseWarp& warp,
                 const MorphParams& params);

}  // namespace celkit::ops
