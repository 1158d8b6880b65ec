// The animation chain of TexToons (sections 3-3.2): frame 1 is painted from the artist's scribbles;
// every later frame k+1 is registered to frame k as rigidly as possible (the whole drawing, and each
// textured region on its own so that an occluded or departing region does not drag its neighbours),
// and the scribbles, depth constraints, pins and texture coordinates are carried along the
// deformation; correction scribbles drawn on frame k+1 (`"frame": k+1`) join there; LazyBrush
// repaints frame k+1 from the carried scribbles; coordinates of pixels nothing reached are
// extrapolated. Paper (transparent labels) is not registered: it and the scribbles on it stay put,
// but for the drawing's outline ink that LazyBrush gave it (drawing_mask), which moves with the
// drawing.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/paint/lazybrush.hpp"
#include "celkit/track/registration.hpp"
#include "celkit/track/transfer.hpp"

namespace celkit::track {

// Lattice cells of 24 px for the chain: on the 12-frame sample 16-px cells drift 6.2 px by frame 12 and
// 24-px ones 4.3 px (mean endpoint error 1->2: 0.70 vs 0.57 px; 32 px: 4.1 px, 0.48 px, 20% slower;
// measured before drawing_mask, which brought 24 px to 0.47 px and left the drift as it was).
inline RegistrationParams sequence_registration()
{
    RegistrationParams p;
    p.cell = 24;
    return p;
}

struct SequenceParams {
    RegistrationParams registration = sequence_registration();
    paint::LazyBrushParams lazybrush;
    Extrapolation extrapolation = Extrapolation::harmonic;
    bool per_region = true;         // also register every textured region on its own
    int min_region_line_pixels = 40;  // below: a region follows the whole drawing's registration
};

// Everything carried from frame to frame, in the coordinates of `frame`.
struct FrameState {
    int frame = 1;        // 1-based
    ImageF grey;          // the line art's luminance in [0, 1]
    ImageI32 labels;      // LazyBrush labels
    std::vector<Scribble> scribbles;     // carried ones plus this frame's corrections
    std::vector<DepthConstraint> depth;  // carried; those that became inconsistent are dropped
    ImageF coords;                       // 2 channels: frame-1 pixel coordinates (identity on frame 1)
    // Per scene pin: its `from` point (given in frame 1) carried to this frame; NaN once lost.
    std::vector<ScenePoint> pin_points;
};

// The drawing registered as a whole by next_frame: the shaded (non-transparent) pixels of `labels`
// plus the line pixels (grey < line_threshold) that reach them through transparent-labelled line
// pixels (8-connected). LazyBrush gives the paper much of the outer contour (on the sample, half of
// frame 1's line pixels): that ink is the character's outline and moves with it, not with the paper.
ImageU8 drawing_mask(const ImageI32& labels, const ImageF& grey, const std::vector<Label>& scene_labels,
                     float line_threshold);

// The scribbles drawn on a given frame.
std::vector<Scribble> scribbles_of_frame(const Scene& scene, int frame);

// Wall times of one frame's chain step, ms, by stage (frame 1 has only `paint`).
struct StepTimes {
    double registration = 0.0;  // the whole drawing
    double regions = 0.0;       // the textured regions on their own
    int region_count = 0;       // regions registered on their own
    double carry = 0.0;         // scribbles, depth and pins moved, the carried depth re-checked
    double paint = 0.0;         // LazyBrush
    double coords = 0.0;        // texture coordinates pushed forward and extrapolated
};

// Frame 1: painted from its scribbles, identity coordinates.
FrameState first_frame(const Scene& scene, const ImageF& grey, const SequenceParams& params, const ops::Exec& exec,
                       StepTimes* times = nullptr);

// Frame prev.frame + 1 from prev and its line art (same size as prev's; InvalidArgument otherwise).
// `deformation` (optional) receives the combined W_{k,k+1}, `times` the stages' times.
FrameState next_frame(const Scene& scene, const FrameState& prev, const ImageF& grey, const SequenceParams& params,
                      const ops::Exec& exec, ImageF* deformation = nullptr, StepTimes* times = nullptr);

}  // namespace celkit::track
