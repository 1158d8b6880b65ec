// The viewer's keys and mouse (input.hpp).
#include "input.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace celkit::viewer {

void handle_keys(Session& s)
{
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureKeyboard && !s.scripted) {
        if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) s.target = s.current + 1;
        if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) s.target = s.current - 1;
        if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) s.target = 1;
        if (ImGui::IsKeyPressed(GLFW_KEY_END, false)) s.target = s.frames;
        if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) s.playing = !s.playing;
        if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) s.fitted = true;
        if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) s.view = {1.0f, 0.0f, 0.0f}, s.fitted = false;
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) s.ed.save_requested = true;
    }
}

void zoom_and_pan(View& view, bool& fitted)
{
    const ImGuiIO& io = ImGui::GetIO();
    if (io.MouseWheel != 0.0f) {
        const float z = std::clamp(view.zoom * std::pow(1.15f, io.MouseWheel), 0.05f, 64.0f);
        const float k = z / view.zoom;
        view.offset_x = io.MousePos.x - k * (io.MousePos.x - view.offset_x);
        view.offset_y = io.MousePos.y - k * (io.MousePos.y - view.offset_y);
        view.zoom = z;
        fitted = false;
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
        view.offset_x += io.MouseDelta.x;
        view.offset_y += io.MouseDelta.y;
        fitted = false;
    }
}

void handle_mouse(Session& s)
{
    const ImGuiIO& io = ImGui::GetIO();
    // Wheel: zoom about the cursor; right or middle drag: pan; left drag: the light.
    if (!io.WantCaptureMouse && !s.scripted) {
        zoom_and_pan(s.view, s.fitted);
        // The cursor in image coordinates (pixel (x, y) covers [x, x + 1) x [y, y + 1)).
        const ScenePoint p{(io.MousePos.x - s.view.offset_x) / s.view.zoom, (io.MousePos.y - s.view.offset_y) / s.view.zoom};
        const bool inside = p.x >= 0.0f && p.y >= 0.0f && p.x < static_cast<float>(s.width) && p.y < static_cast<float>(s.height);
        if (s.ed.tool == Tool::scribble || s.ed.tool == Tool::depth) {
            if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && inside) s.ed.stroke = {p};
            if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !s.ed.stroke.empty() && inside) {
                const ScenePoint& last = s.ed.stroke.back();
                if (s.ed.tool == Tool::depth) s.ed.stroke.resize(1), s.ed.stroke.push_back(p);
                else if (std::hypot(p.x - last.x, p.y - last.y) >= 1.5f) s.ed.stroke.push_back(p);
            }
            if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && !s.ed.stroke.empty()) {
                if (s.ed.tool == Tool::scribble) {
                    Scribble sc;
                    sc.label = s.ed.label, sc.points = s.ed.stroke, sc.hard = s.ed.hard, sc.frame = s.current;
                    s.ed.scene.scribbles.push_back(sc);
                    s.worker.edit(s.ed.scene, s.current);
                    s.ed.message = "scribble added on frame " + std::to_string(s.current) + " (unsaved)";
                } else if (s.current != 1) {
                    s.ed.message = "depth arrows are drawn on frame 1 (the chain carries them)";
                } else if (s.ed.stroke.size() == 2) {
                    DepthConstraint c;
                    c.front = s.ed.stroke[0], c.back = s.ed.stroke[1];
                    s.ed.scene.depth.push_back(c);
                    s.worker.edit(s.ed.scene, 1);
                    s.ed.message = "depth arrow added (unsaved)";
                }
                s.ed.stroke.clear();
            }
        } else if (s.ed.tool == Tool::erase) {
            if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
                // Points of this frame's own scribbles within 6 screen px of the cursor go.
                const float r = 6.0f / s.view.zoom;
                bool changed = false;
                auto& all = s.ed.scene.scribbles;
                for (Scribble& sc : all) {
                    if (sc.frame != s.current) continue;
                    const std::size_t before = sc.points.size();
                    std::erase_if(sc.points, [&](const ScenePoint& q) { return std::hypot(q.x - p.x, q.y - p.y) < r; });
                    changed = changed || sc.points.size() != before;
                }
                std::erase_if(all, [](const Scribble& sc) { return sc.points.empty(); });
                if (changed) {
                    s.worker.edit(s.ed.scene, s.current);
                    s.ed.message = "erased on frame " + std::to_string(s.current) + " (unsaved)";
                }
            }
        } else if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            // A virtual trackball over the frame: the cursor's offset from the frame's centre,
            // in units of half its smaller side, is the light's (x, y).
            const float r = 0.5f * s.view.zoom * static_cast<float>(std::min(s.width, s.height));
            float lx = (io.MousePos.x - (s.view.offset_x + 0.5f * s.view.zoom * static_cast<float>(s.width))) / r;
            float ly = (io.MousePos.y - (s.view.offset_y + 0.5f * s.view.zoom * static_cast<float>(s.height))) / r;
            const float len = std::hypot(lx, ly);
            if (len > 0.98f) lx *= 0.98f / len, ly *= 0.98f / len;
            s.look.settings.shading.light = {lx, ly, std::sqrt(std::max(0.0f, 1.0f - lx * lx - ly * ly))};
        }
    }
}

void advance_playback(Session& s)
{
    using Clock = Session::Clock;
    // Playback at the scene's rate; a frame not rendered yet holds the playhead (shown as computing).
    if (s.playing && std::chrono::duration<double>(Clock::now() - s.last_step).count() >= 1.0 / s.scene.fps) {
        const int next = s.current % s.frames + 1;
        if (const auto f = s.worker.frame(next); f && s.worker.current(*f)) {
            s.target = next;
            s.last_step = Clock::now();
        }
    }
}

}  // namespace celkit::viewer
