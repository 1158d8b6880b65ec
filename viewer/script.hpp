// `celkit-viewer --script FILE`: UI actions replayed one per drawn frame, for end-to-end tests and
// demos. One action per line, `#` starts a comment:
//   frame K                      move the playhead to frame K
//   wait                         until the playhead's frame is rendered with the current look
//   pass NAME                    frame | labels | depth | normals | uv | shading | ao | flat
//   layer NAME on|off            color | texture | shading | rounding | occlusion | lines
//   light X Y Z                  direction towards the light (x right, y down, z to the viewer)
//   ambient A | rounding S | occlusion RADIUS STRENGTH
//   scribble LABEL X Y [X Y ...] a scribble of that label on the playhead's frame (repaints it)
//   depth FX FY BX BY            a depth arrow on frame 1: (FX, FY) in front of (BX, BY)
//   save FILE.json               write the edited scene there
//   resize W H                   resize the window (the swapchain is recreated)
//   screenshot FILE.png          wait, then write what the window shows
//   quit
// The whole file is checked before the window opens: errors name the file and line.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace celkit {
struct Scene;
}

namespace celkit::viewer {

struct Action {
    enum class Kind { frame, wait, pass, layer, light, ambient, rounding, occlusion, scribble, depth, save, resize, screenshot, quit } kind;
    std::string name;            // pass or layer name, screenshot file
    std::vector<float> values;   // frame number, on (1) / off (0), light, ambient, ...
    int line = 0;
};

std::vector<Action> parse_script(const std::filesystem::path& file);
// The actions' frames and labels against the scene, before the window opens (errors name file:line).
void check_script(const std::vector<Action>& script, const Scene& scene, const std::filesystem::path& file);

}  // namespace celkit::viewer
