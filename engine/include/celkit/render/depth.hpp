// Depth layering of a painted frame (the depth step of TexToons, after Sykora et al. 2010, "Adding
// depth to cartoons using sparse depth (in)equalities", reduced to an ordering): the regions of the
// label image get integer depth levels from the scene's depth constraints.
//
// Regions are the 4-connected components of equal label. An "equal" constraint joins the regions under
// its points into one group (one level, and no depth step between them for the later passes); a
// "front_back" constraint puts the group under `front` in front of the group under `back`. Regions that
// no constraint touches lie behind every constrained region they touch (4-neighbours). Transparent
// labels (paper) are the farthest, level 0; every other region has a level >= 1, and a region in front
// of another has a strictly larger level: level = 1 + the longest chain of regions behind it, so the
// levels are as small as the constraints allow. Contradictions (a cycle, a region in front of itself,
// a transparent region in front of something) are InvalidArgument naming the constraints, e.g.
// `depth constraints contradict each other: depth[0] (front (130, 90) "arm" over back (300, 40)
// "body"), depth[3] (front ... ) form a cycle`.
#pragma once

#include <string>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"

namespace celkit::render {

struct DepthLayers {
    ImageI32 region;         // per pixel: its region, 0 .. regions - 1, numbered in scan order of first pixel
    std::vector<int> label;  // per region: its label index
    // Per region: its group, 0 .. groups - 1 in order of the groups' first regions. Regions joined by
    // "equal" constraints share a group; every other region is a group of its own.
    std::vector<int> group;
    std::vector<int> level;  // per region: depth level, larger = nearer; transparent 0, others >= 1
    int max_level = 0;       // largest level (0 when every region is transparent)
};

// labels: 1 channel, every pixel a valid index into scene_labels (the LazyBrush label pass).
// constraints: the scene's depth constraints; points are pixels of this image, (x, y) in pixel
// (floor(x), floor(y)). Throws InvalidArgument naming the constraint (`depth[2].front: ...`) for a
// point outside the image, a "front" or "equal" point on a transparent label (a "back" point there is
// allowed: it is redundant), fewer than two "equal" points, front and back in one region or in regions
// made equal, and for cycles. Near-linear in the number of pixels (union-find); no recursion.
DepthLayers resolve_depth(const ImageI32& labels, const std::vector<Label>& scene_labels,
                          const std::vector<DepthConstraint>& constraints);

// The depth pass d: per pixel, float(level of its region); larger = nearer.
// Whether the constraints are consistent with the labels, without throwing: "" when resolve_depth would
// succeed, else its message (a point outside the frame or on a transparent label, front and back in
// one region or equal group, a cycle). InvalidArgument only for a malformed label image, as there.
std::string depth_conflict(const ImageI32& labels, const std::vector<Label>& scene_labels,
                           const std::vector<DepthConstraint>& constraints);

ImageF depth_map(const DepthLayers& layers);

}  // namespace celkit::render
