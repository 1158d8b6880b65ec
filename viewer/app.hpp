// celkit-viewer's window: the frame on the screen, the timeline and the keys (app.cpp). The pipeline
// itself is the engine's (FrameWorker drives it); this is input, layout and presentation only.
#pragma once

#include <filesystem>
#include <string>

#include "celkit/ops/backend.hpp"

namespace celkit::viewer {

struct AppOptions {
    std::filesystem::path scene;       // the scene file
    bool sample = false;               // it is the bundled sample
    int frame = 1;                     // the frame shown first
    std::filesystem::path screenshot;  // non-empty: show `frame`, write what the window shows here, exit
    std::filesystem::path script;      // non-empty: actions to replay (script.hpp); --screenshot runs after them
    ops::Backend chain_backend = ops::Backend::cpu;  // the animation chain's backend (rendering is always GPU)
    double timeout_s = 600.0;          // --screenshot gives up after this long
    bool validation = false;           // Vulkan validation layer on (CELKIT_VALIDATION=1)
    bool bench = false;                // --bench: measure the interactive loop, print, exit
    std::string solves = "auto";       // where the frames' Laplace solves run: auto, cpu (host) or gpu
};

// Runs the window until it is closed (or the screenshot is written); returns the exit status. Errors
// (bad scene, no display, no Vulkan device) are exceptions for main() to report.
int run_app(const AppOptions& options);

}  // namespace celkit::viewer
