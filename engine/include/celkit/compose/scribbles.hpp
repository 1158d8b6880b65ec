// Composition scribbles (Sykora, Buriánek, Žára, "Sketching Cartoons by Example", 2005, section 2.7):
// two line strips drawn by the user, one over a fragment in its source and one where and how it should
// go, turned into corresponding feature-line pairs for the metamorphosis (ops/morph.hpp).
//
// Correspondence is by arc length: the point at fraction t of the source strip's length goes to the
// point at fraction t of the target's. The pairs are chords between corresponding points. It starts
// with one chord pair (the two whole strips) and subdivides where a strip does not follow its chord
// (the paper's Fig. 8: a straight source laid along a curved target is cut where the target bends): the
// interval whose strips deviate most from their chords is split at the parameter of the largest
// deviation, until every deviation is within `tolerance` pixels or `max_pairs` is reached.
#pragma once

#include <vector>

#include "celkit/ops/morph.hpp"

namespace celkit::compose {

using Strip = std::vector<ops::Point2>;

float strip_length(const Strip& strip);
// The point at arc-length fraction t in [0, 1].
ops::Point2 point_at(const Strip& strip, float t);

struct CorrespondParams {
    float tolerance = 1.0f;  // pixels
    int max_pairs = 64;
};

// Strips of at least 2 points and non-zero length (InvalidArgument naming `what` otherwise).
std::vector<ops::FeatureLinePair> correspond(const Strip& source, const Strip& target, const CorrespondParams& params = {});
void check_strip(const Strip& strip, const char* what);

}  // namespace celkit::compose
