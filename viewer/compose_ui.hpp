// The composition mode's window state, panel and overlay (compose_ui.cpp); the loop, input and script
// are compose_app.cpp's.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "compose_editor.hpp"
#include "compose_worker.hpp"
#include "presenter.hpp"

namespace celkit::viewer {

// What the left mouse button does: on the source pane (select, force, cut, source scribble) or on the
// canvas (target scribble, move).
enum class ComposeTool { points, scribble, curve, force, cut, source_scribble, target_scribble, move };

// The image on the screen: the canvas at (0, 0), the source pane to its right.
inline constexpr int kPaneGap = 12;

struct ComposeUi {
    ComposeTool tool = ComposeTool::points;
    bool closed_curve = true;          // the curve tool draws a closed curve
    std::vector<ops::Point2> stroke;   // being drawn (source or canvas pixels)
    int stroke_serial = 0;             // groups a live stroke's edits into one undo step
    char source_text[1024] = {};       // the panel's source field
    std::string message;               // the last action's outcome
    bool save_requested = false, export_requested = false, load_requested = false;
    View view;
    bool fitted = true;
    int canvas_w = 0, canvas_h = 0;    // of the composition
    int pane_w = 0, pane_h = 0;        // of the source shown (0: none)
    double last_highlight_ms = -1.0, last_outline_ms = -1.0, last_canvas_ms = -1.0;  // the latest latencies
};

// The controls at the right: source, tools, mode and transform, the fragments' order, undo/redo,
// save and export, and the worker's status.
void compose_panel(ComposeUi& ui, ComposeEditor& ed, const ComposeView& view, int ww, int wh);
// The draft's selection and scribbles over the two panes, the stroke being drawn, and in rigid mode the
// draft's handle on the canvas: its transformed bounding box and centre (`shown`: the source pane on the
// screen, whose extraction gives the bounds; may be null).
void compose_overlay(const ComposeUi& ui, const ComposeEditor& ed, const SourcePane* shown);

}  // namespace celkit::viewer
