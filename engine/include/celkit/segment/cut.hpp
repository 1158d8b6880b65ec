// Segmentation scribbles (Sykora, Buriánek, Žára, "Sketching Cartoons by Example", 2005, section 2.2,
// the optional scribbles that correct the unsupervised segmentation): a stroke drawn across a region
// cuts it where the user wants it cut, e.g. a hand that touches a sleeve in the same colour with no line
// between them. The selection file's "cuts" (segment/select.hpp) are applied before its selection.
#pragma once

#include <vector>

#include "celkit/segment/select.hpp"

namespace celkit::segment {

// The segmentation with every region a cut crosses split into the 4-connected parts the cut leaves
// of it on the dense grid. The cut becomes outline one dense pixel wide (an 8-connected raster of each
// polyline, which no 4-connected path crosses), so the parts meet across it. A part keeps its parent's
// class, colour and cluster; ids are renumbered in raster order of the input map (as segment() numbers
// them), and a part that wins no input pixel joins the outline. Coordinates are input pixels; cuts may
// leave the image (the part inside counts). A cut through no region changes nothing.
// s is taken by value: without cuts it comes back as it is, moved.
Segmentation apply_cuts(Segmentation s, const std::vector<std::vector<SelectionPoint>>& cuts);

}  // namespace celkit::segment
