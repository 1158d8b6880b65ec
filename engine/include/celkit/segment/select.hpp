// Fragment selection (Sykora, Buriánek, Žára, "Sketching Cartoons by Example", 2005, section 2.4): the
// user picks regions of a segmented cartoon (segment/segment.hpp) by clicking points, by scribbling over
// them, or by drawing a free-form curve around them; background regions are selected only when the
// selection forces them (a part the classifier got wrong).
//
// Coordinates are input pixels, origin top-left, x right, y down; (x, y) lies in pixel (floor(x),
// floor(y)). The tests run on the dense (supersampled) label map, so selection sees the outlines at
// sub-pixel accuracy.
//
// - points: the region under each point; a point on an outline takes the nearest region within
//   `SelectParams::snap_radius` input pixels (a click that misses a thin region by a line's width).
// - scribbles: every region a polyline crosses (a one-point scribble is a point).
// - curve, open: the regions it crosses, like a scribble.
// - curve, closed (the last point joins the first, so a sloppy curve need not meet its start): the
//   regions with at least `inside_fraction` of their area inside the curve (non-zero winding, so loops
//   of a sloppy stroke count once). The curve may overshoot into a neighbour or cut a corner off a
//   wanted region: only the majority counts. A closed curve with no region mostly inside it (drawn
//   within one region) selects the regions it crosses instead.
#pragma once

#include <array>
#include <filesystem>
#include <string_view>
#include <vector>

#include "celkit/segment/segment.hpp"

namespace celkit::segment {

using SelectionPoint = std::array<float, 2>;

struct Selection {
    std::vector<SelectionPoint> points;
    std::vector<std::vector<SelectionPoint>> scribbles;
    std::vector<SelectionPoint> curve;  // none or >= 2 points
    bool closed = false;
    bool force = false;  // take the regions hit whatever their class (background included)
    std::vector<std::vector<SelectionPoint>> cuts;  // segmentation scribbles, >= 2 points each (segment/cut.hpp)
};

// Selection files (JSON): an object with any of
//   "points": [[x, y], ...], "scribbles": [[[x, y], ...], ...], "curve": [[x, y], ...], "closed": bool,
//   "force": bool (take background regions too), "cuts": [[[x, y], ...], ...] (strokes that cut the
//   regions they cross before the selection applies, segment/cut.hpp)
// and at least one point in all. Unknown keys, "closed" without "curve" and malformed values are
// errors naming the JSON path (core/json_read.hpp); load_selection prefixes the file name.
Selection parse_selection(std::string_view json_text);
Selection load_selection(const std::filesystem::path& file);

struct SelectParams {
    float snap_radius = 3.0f;       // input pixels
    float inside_fraction = 0.5f;   // closed curves: share of a region's area that must be inside
};

// The selected foreground region ids, ascending (Segmentation::regions[id - 1]). Points outside the
// image are errors (InvalidArgument naming the point, e.g. "points[1]: (800, 20) is outside the image
// (720x576)"); scribbles and curves may leave the image (the part inside counts). A selection that
// selects no region is an error too, naming how many background regions it hit unless it forces them.
std::vector<int> select_regions(const Segmentation& s, const Selection& selection, const SelectParams& params = {});

}  // namespace celkit::segment
