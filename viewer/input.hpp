// The viewer's keys and mouse on the session (input.cpp): arrows, Home/End, Space (play), F (fit), 1
// (pixel-exact), Ctrl+S; the wheel zooms about the cursor, a right or middle drag pans, a left drag
// uses the tool (light trackball, scribble, erase, depth arrow). Nothing while a script drives the window.
#pragma once

#include "session.hpp"

namespace celkit::viewer {

void handle_keys(Session& s);
// The wheel zooms `view` about the cursor, a right or middle drag pans it (both modes of the viewer);
// either leaves the fitted view.
void zoom_and_pan(View& view, bool& fitted);
void handle_mouse(Session& s);
// Playback at the scene's rate; a frame not rendered yet holds the playhead (shown as computing).
void advance_playback(Session& s);

}  // namespace celkit::viewer
