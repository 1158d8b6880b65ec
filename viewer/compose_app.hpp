// celkit-viewer's composition mode (`--composition FILE`, compose_app.cpp): the canvas of a composition
// file and a source pane side by side, the tools of the sketch interface (select, force, cut, source and
// target scribbles, mode, rigid transform), the fragment order, undo / redo, save and SVG export. The
// work runs on the ComposeWorker; the window only draws and takes input.
#pragma once

#include <filesystem>
#include <string>

namespace celkit::viewer {

struct ComposeAppOptions {
    std::filesystem::path composition;  // the file (it may not exist yet: an empty canvas)
    int canvas_width = 720, canvas_height = 576;  // of a new composition
    std::filesystem::path source;       // the source pane's cartoon at start (default: the last fragment's)
    std::filesystem::path script;       // non-empty: actions to replay (compose_script.hpp)
    std::filesystem::path screenshot;   // non-empty: wait for the canvas, write the window there, exit
    double timeout_s = 600.0;           // a blocking action gives up after this long
    bool validation = false;
    bool bench = false;                 // --bench: the latencies of the sketch interface, printed
    std::string backend = "auto";       // where the segmentation, distance fields and warps run
};

int run_compose_app(const ComposeAppOptions& options);

}  // namespace celkit::viewer
