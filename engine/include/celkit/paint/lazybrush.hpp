// LazyBrush painting (Sykora, Dingliana, Collins 2009, as used by TexToons section 3): every pixel of
// a line drawing gets the label of the scribble whose region it lies in, by a sequence of two-label
// min-cuts (cut_graph, Boost's Boykov-Kolmogorov max-flow).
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
//
// Speed: each cut runs separately on every 4-connected component of the unassigned pixels, on the
// component's bounding box; a component with scribbles of only one side needs no max-flow (its min cut
// is empty), so after the first cuts most components are settled without one. This is exact: the
// components share no edge. Paper far from every line is contracted to one node per connected area
// (contract_distance), which leaves a graph of about the line band's size. A repaint after a scribble edit (LazyBrush::repaint) recuts only the
// regions the edit touches (see there).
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
    // Paper pixels farther than this from every line pixel are contracted to one graph node per
    // connected area for the max-flow (0: no contraction). Exact unless the cut would have to cross
    // such paper, i.e. through a gap wider than about twice this distance.
    float contract_distance = 8.0f;
};

// Pixels covered by a scribble: within width / 2 of its polyline (a single point: a disc).
// Returns, per pixel, the scribble's label, or -1; later scribbles overwrite earlier ones; `hard` and
// `widths` (optional) receive the covering scribble's hard flag and width.
ImageI32 rasterize_scribbles(const std::vector<Scribble>& scribbles, int width, int height, ImageU8* hard = nullptr,
                             ImageF* widths = nullptr);

// A painting session on one drawing: the prefilter runs once (on exec's backend), then paint() and
// repaint() run the cuts on the CPU.
class LazyBrush {
public:
    // intensity: grey in [0, 1] (paper 1, lines 0). label_count labels; scribbles' label indices below it.
    LazyBrush(const ImageF& intensity, int label_count, const LazyBrushParams& params, const ops::Exec& exec);

    // Paints from scratch.
    const ImageI32& paint(const std::vector<Scribble>& scribbles);
    // Paints after an edit of the scribbles given to the last paint()/repaint() (the viewer's case): the
    // labels of the regions under the changed scribble pixels, and of the changed scribbles, are recut
    // over those regions only; every other pixel keeps its label and acts as a fixed neighbour. So an
    // edit inside the arm never repaints the leg. Falls back to paint() when there was no painting yet
    // or a recut label lost its last scribble (its region must go to the neighbours).
    const ImageI32& repaint(const std::vector<Scribble>& scribbles);

    const ImageI32& labels() const { return labels_; }
    const ImageF& prefiltered() const { return boosted_; }
    // Max-flow runs and the pixels they covered in the last paint()/repaint().
    int last_cuts() const { return cuts_; }
    std::size_t last_cut_pixels() const { return cut_pixels_; }
    std::size_t last_cut_nodes() const { return cut_nodes_; }

private:
    void validate(const std::vector<Scribble>& scribbles) const;
    void rasterize(const std::vector<Scribble>& scribbles);
    void flood_reach();
    void cut_sequence(const std::vector<int>& order);

    ImageF boosted_;
    std::vector<unsigned char> deep_;  // contracted paper (see LazyBrushParams::contract_distance)
    int label_count_;
    LazyBrushParams params_;
    std::vector<Scribble> scribbles_;
    ImageI32 scribbled_;
    ImageU8 hard_;
    ImageF widths_;
    std::vector<unsigned char> reached_;
    ImageI32 labels_;
    bool painted_ = false;
    int cuts_ = 0;
    std::size_t cut_pixels_ = 0, cut_nodes_ = 0;
};

// One painting: LazyBrush(intensity, label_count, params, exec).paint(scribbles).
ImageI32 lazybrush(const ImageF& intensity, const std::vector<Scribble>& scribbles, int label_count,
                   const LazyBrushParams& params, const ops::Exec& exec);

}  // namespace celkit::paint
