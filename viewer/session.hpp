// The state of a running viewer window (app.cpp): the playhead, the look, the view, playback and the
// scene being edited. The input handlers (input.cpp), the panels (panels.cpp) and the script's actions
// (actions.cpp) change it; the app commits it to the FrameWorker once per drawn frame.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "celkit/core/scene.hpp"
#include "frame_worker.hpp"
#include "presenter.hpp"

namespace celkit::viewer {

// What the left mouse button does on the frame.
enum class Tool { light, scribble, erase, depth };

// The editing state: the scene as edited in the window, the tool and what is being drawn.
struct Editor {
    Scene scene;
    bool read_only = false;  // the bundled sample: save refuses
    Tool tool = Tool::light;
    int label = 1;
    bool hard = false;
    bool show = false;                // draw the scribbles and depth arrows over the frame (always
                                      // while an editing tool is chosen)
    std::vector<ScenePoint> stroke;   // the scribble or arrow being drawn (image coordinates)
    std::string message;              // the last save or edit message
    bool save_requested = false;
};

struct Session {
    using Clock = std::chrono::steady_clock;
    const Scene& scene;  // as loaded (the panels' "reset to the scene")
    std::filesystem::path scene_file;
    int frames = 0;          // in the scene
    int width = 0, height = 0;  // of the frames
    FrameWorker& worker;
    Look look;
    View view;
    bool fitted = true;   // the view follows the window's size
    bool playing = false;
    bool scripted = false;  // a script drives the window: no keys or mouse
    int current = 1;      // the playhead
    int target = 1;       // where the input of this drawn frame moves it
    Clock::time_point last_step = Clock::now();  // of playback
    Editor ed;
};

// Saves the edited scene over its file (atomically; the loader refused unknown keys, so nothing of the
// file is lost), or to `file` when given; the outcome goes into ed.message.
void save(Editor& ed, const std::filesystem::path& scene_file, const std::filesystem::path& file = {});

}  // namespace celkit::viewer
