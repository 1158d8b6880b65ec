// `celkit-viewer --composition FILE --script SCRIPT`: the composition mode's actions replayed one per
// drawn frame, for tests and demos. One action per line, `#` starts a comment; coordinates are source
// pixels for the selection and the source scribble, canvas pixels for the target scribble:
//   source PATH                          the source cartoon of the next fragment (relative to the
//                                        current directory)
//   select points X Y [X Y ...]          add points to the selection
//   select scribble X Y [X Y ...]        add a scribble to the selection
//   select curve open|closed X Y ...     the selection's sloppy curve (at least 2 points)
//   force X Y                            force the region under the point into the selection
//   cut X Y X Y [...]                    a segmentation scribble: cut the regions it crosses
//   source-scribble X Y X Y [...]        the fragment's scribble in its source
//   target-scribble X Y X Y [...]        where and how it goes on the canvas
//   mode uniform|warp|rigid
//   transform translate DX DY | rotate DEG | scale S | flip | mirror   (rigid; relative to the current)
//   add                                  the fragment joins the composition (top of the order)
//   delete K | raise K | lower K | duplicate K    the composition's fragment K (1 = bottom)
//   undo | redo
//   wait                                 until the canvas shows the current state
//   save [OUT.json]                      the composition (default: the --composition file)
//   export-svg OUT.svg                   the composition as vectors (as celkit compose --svg)
//   screenshot OUT.png                   wait, then write what the window shows
//   quit
// The whole file is checked before the window opens; errors name the file and line. While it runs, an
// action that cannot be done (a point outside the source, `add` with nothing selected, a selection
// that selects nothing) stops the viewer with one line naming it, exit status 1.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace celkit::viewer {

struct ComposeAction {
    enum class Kind {
        source, select_points, select_scribble, select_curve, force, cut, source_scribble, target_scribble, mode,
        translate, rotate, scale, flip, mirror, add, remove, raise, lower, duplicate, undo, redo, wait, save,
        export_svg, screenshot, quit
    } kind;
    std::string name;           // path, mode
    std::vector<float> values;  // coordinates, amounts, fragment number
    bool closed = false;        // select curve closed
    int line = 0;
    std::string where;          // "FILE:LINE: " for the messages while it runs
    bool blocking() const;      // waits for the worker (add, wait, save, export-svg, screenshot, quit)
};

std::vector<ComposeAction> parse_compose_script(const std::filesystem::path& file);

}  // namespace celkit::viewer
