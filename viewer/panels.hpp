// The viewer's panels and overlays, drawn with Dear ImGui once per frame (panels.cpp).
#pragma once

#include <vulkan/vulkan.h>

#include <vector>

#include "frame_worker.hpp"
#include "session.hpp"

namespace celkit::viewer {

inline constexpr int kPanelHeight = 92;     // the timeline panel at the bottom of the window
inline constexpr int kControlsWidth = 290;  // the controls panel at the right

// A titled separator in a panel (ImGui 1.86 has no SeparatorText).
void section(const char* title);

// Zoom 1 at the top-left when the frame fits beside and above the panels, else fitted and centred.
View fit_view(VkExtent2D window, int width, int height, bool pixel_exact);

// The timeline: play, step, the frame slider (moves s.target) and the status of the frames.
void timeline_panel(Session& s, const FrameWorker::Status& st, const Frame* latest, bool ready, int ww, int wh);
// The controls: the pass shown, the layers, the light and the effect parameters (edits `look`), the
// editing tools (edits `ed`) and the last render's stages.
void controls_panel(Look& look, Editor& ed, const Scene& scene, const Frame* shown, int ww, int wh);
// The scribbles and depth arrows of the shown frame over the image, and the stroke being drawn.
void draw_overlay(const Editor& ed, const std::vector<Scribble>& scribbles, const std::vector<DepthConstraint>& depth,
                  const View& view);
// "computing frame K" over the image while the frame on the screen is an older one.
void computing_note(int current);

}  // namespace celkit::viewer
