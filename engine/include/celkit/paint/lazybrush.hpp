// LazyBrush painting (Sykora, Dingliana, Collins 2009, as used by TexToons section 3): every pixel of
// a line drawing gets the label of the scribble whose region it lies in, by a sequence of two-label
// min-cuts (grid_cut, Boost's Boykov-Kolmogorov max-flow).
//
// Energy of one cut (label i against the labels after it): between 4-neighbours p, q a smoothness
// capacity 1 + K min(I'_p, I'_q), cheap across dark lines (I' ~ 0) and expensive on paper (I' ~ 1),
// with K = 2 (W + H) (the image perimeter, so a cut through paper never pays off); soft scribble
// pixels hold their label with lambda K / width (lambda = 0.95: per unit of scribble length, dropping
// a sloppy scribble that crosses a line costs lambda K, less than the 2 (1 + K) of cutting around it
// through paper, so it is cut off at the line instead of leaking), hard ones with an infinite capacity. I' is the grey intensity with
// dark lines boosted by the LoG (I' = clamp(I + boost * min(R, 0)), R = -sigma^2 laplacian(G * I)), so
// thin and faint strokes cut as well as thick ones.
//
// Reach: pixels that no scribble reaches through non-line pixels (I' >= line_threshold, 4-connected),
// together with line pixels that touch no reached pixel, get the background label before any cut,
// and every cut is restricted to the pixels still unassigned. Line pixels go to the region of the cut
// that takes them (the cut runs through the cheap line).
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::paint {

struct LazyBrushParams {
    float lambda = 0.95f;          // soft scribble strength, times K
    float prefilter_sigma = 1.0f;  // LoG scale of the line boost, input pixels (0: no prefilter)
    float boost = 4.0f;            // I' = clamp(I + boost * min(R, 0))
    float line_threshold = 0.5f;   // I' below: a line pixel (reach only)
    int background_label = 0;      // label of unreached pixels (the scene's first label by default)
};

// Pixels covered by a scribble: within width / 2 of its polyline (a single point: a disc).
// Returns, per pixel, the scribble's label, or -1; later scribbles overwrite earlier ones; `hard` and
// `widths` (optional) receive the covering scribble's hard flag and width.
ImageI32 rasterize_scribbles(const std::vector<Scribble>& scribbles, int width, int height, ImageU8* hard = nullptr,
                             ImageF* widths = nullptr);

// intensity: grey in [0, 1] (paper 1, lines 0). labels: label_count labels, scribbles' label indices
// below it. The prefilter runs on exec's backend; the cuts on the CPU.
ImageI32 lazybrush(const ImageF& intensity, const std::vector<Scribble>& scribbles, int label_count,
                   const LazyBrushParams& params, const ops::Exec& exec);

}  // namespace celkit::paint
