// The viewer's panels (panels.hpp): the timeline at the bottom, the controls at the right, the
// overlay of scribbles and depth arrows, and the "computing" note.
#include "panels.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>

namespace celkit::viewer {

namespace {

std::string stage_summary(const render::FrameStats& stats)
{
    std::string s;
    double total = 0.0;
    for (const render::StageTime& t : stats.stages) {
        char b[64];
        std::snprintf(b, sizeof b, "%s%s %.0f", s.empty() ? "" : ", ", t.stage.c_str(), t.gpu_ms >= 0.0 ? t.gpu_ms : t.wall_ms);
        s += b;
        total += t.wall_ms;
    }
    char b[48];
    std::snprintf(b, sizeof b, " ms (render %.0f ms)", total);
    return s + b;
}

ImU32 label_colour(const Label& l)
{
    if (l.kind == LabelKind::color)
        return IM_COL32(static_cast<int>(l.color[0] * 255.0f), static_cast<int>(l.color[1] * 255.0f), static_cast<int>(l.color[2] * 255.0f), 255);
    return l.kind == LabelKind::texture ? IM_COL32(230, 200, 60, 255) : IM_COL32(120, 170, 255, 255);
}

}  // namespace

void section(const char* title)
{
    ImGui::Spacing();
    ImGui::TextDisabled("%s", title);
    ImGui::Separator();
}

View fit_view(VkExtent2D window, int width, int height, bool pixel_exact)
{
    const float area_w = std::max(1.0f, static_cast<float>(window.width) - kControlsWidth);
    const float area_h = std::max(1.0f, static_cast<float>(window.height) - kPanelHeight);
    const float fit = std::min(area_w / static_cast<float>(width), area_h / static_cast<float>(height));
    if (pixel_exact || fit >= 1.0f) return {1.0f, 0.0f, 0.0f};
    return {fit, 0.5f * (area_w - fit * static_cast<float>(width)), 0.5f * (area_h - fit * static_cast<float>(height))};
}

void draw_overlay(const Editor& ed, const std::vector<Scribble>& scribbles, const std::vector<DepthConstraint>& depth,
                  const View& view)
{
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    auto at = [&](const ScenePoint& p) { return ImVec2(view.offset_x + p.x * view.zoom, view.offset_y + p.y * view.zoom); };
    auto polyline = [&](const std::vector<ScenePoint>& pts, ImU32 colour, float width) {
        if (pts.size() == 1) dl->AddCircleFilled(at(pts[0]), 0.5f * width + 1.0f, colour);
        for (std::size_t i = 1; i < pts.size(); ++i) dl->AddLine(at(pts[i - 1]), at(pts[i]), colour, width);
    };
    if (ed.show || ed.tool != Tool::light) {
        for (const Scribble& s : scribbles)
            polyline(s.points, label_colour(ed.scene.labels[static_cast<std::size_t>(s.label)]), std::max(1.5f, s.width * view.zoom * 0.5f));
        for (const DepthConstraint& c : depth) {
            if (c.kind == DepthKind::equal) {
                polyline(c.equal, IM_COL32(255, 255, 255, 200), 1.5f);
                continue;
            }
            dl->AddLine(at(c.front), at(c.back), IM_COL32(255, 60, 200, 230), 2.0f);
            dl->AddCircleFilled(at(c.front), 4.0f, IM_COL32(255, 60, 200, 230));
            dl->AddCircle(at(c.back), 5.0f, IM_COL32(255, 60, 200, 230), 0, 2.0f);
        }
    }
    if (!ed.stroke.empty()) {
        const ImU32 colour = ed.tool == Tool::depth ? IM_COL32(255, 60, 200, 255) : label_colour(ed.scene.labels[static_cast<std::size_t>(ed.label)]);
        polyline(ed.stroke, colour, 3.0f);
    }
}

void controls_panel(Look& look, Editor& ed, const Scene& scene, const Frame* shown, int ww, int wh)
{
    ImGui::SetNextWindowPos(ImVec2(static_cast<float>(ww - kControlsWidth), 0.0f));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kControlsWidth), static_cast<float>(std::max(1, wh - kPanelHeight))));
    ImGui::Begin("controls", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                          ImGuiWindowFlags_NoSavedSettings);
    int pass = static_cast<int>(look.pass);
    ImGui::SetNextItemWidth(150.0f);
    if (ImGui::Combo("pass", &pass, kPassNames, IM_ARRAYSIZE(kPassNames))) look.pass = static_cast<Pass>(pass);
    section("layers");
    render::Layers& l = look.settings.layers;
    ImGui::Checkbox("colour", &l.color);
    ImGui::SameLine(100.0f);
    ImGui::Checkbox("texture", &l.texture);
    ImGui::SameLine(190.0f);
    ImGui::Checkbox("lines", &l.lines);
    ImGui::Checkbox("shading", &l.shading);
    ImGui::SameLine(100.0f);
    ImGui::Checkbox("rounding", &l.rounding);
    ImGui::SameLine(190.0f);
    ImGui::Checkbox("AO", &l.occlusion);
    section("light (drag on the frame)");
    std::array<float, 3>& light = look.settings.shading.light;
    ImGui::Text("direction %.2f %.2f %.2f", static_cast<double>(light[0]), static_cast<double>(light[1]), static_cast<double>(light[2]));
    ImGui::SliderFloat("ambient", &look.settings.shading.ambient, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    section("effects");
    ImGui::SliderFloat("rounding", &look.settings.rounding.strength, 0.0f, 2.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    ImGui::SliderFloat("AO radius", &look.settings.occlusion.radius, 1.0f, 40.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    ImGui::SliderFloat("AO strength", &look.settings.occlusion.strength, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::Button("reset to the scene")) look.settings = render::RenderSettings::of(scene);
    section("edit (left drag on the frame)");
    int tool = static_cast<int>(ed.tool);
    ImGui::RadioButton("light", &tool, 0);
    ImGui::SameLine();
    ImGui::RadioButton("scribble", &tool, 1);
    ImGui::SameLine();
    ImGui::RadioButton("erase", &tool, 2);
    ImGui::SameLine();
    ImGui::RadioButton("depth", &tool, 3);
    ed.tool = static_cast<Tool>(tool);
    ImGui::SetNextItemWidth(150.0f);
    if (ImGui::BeginCombo("label", ed.scene.labels[static_cast<std::size_t>(ed.label)].name.c_str())) {
        for (std::size_t i = 0; i < ed.scene.labels.size(); ++i)
            if (ImGui::Selectable(ed.scene.labels[i].name.c_str(), static_cast<int>(i) == ed.label)) ed.label = static_cast<int>(i);
        ImGui::EndCombo();
    }
    ImGui::SameLine();
    ImGui::Checkbox("hard", &ed.hard);
    ImGui::Checkbox("show scribbles", &ed.show);
    ImGui::SameLine();
    if (ImGui::Button("save (Ctrl+S)")) ed.save_requested = true;
    if (!ed.message.empty()) ImGui::TextWrapped("%s", ed.message.c_str());
    if (shown) {
        section("last render of this frame");
        for (const render::StageTime& t : shown->stats.stages) {
            if (t.gpu_ms >= 0.0)
                ImGui::Text("%-10s %7.1f ms  (GPU %.1f)", t.stage.c_str(), t.wall_ms, t.gpu_ms);
            else
                ImGui::Text("%-10s %7.1f ms", t.stage.c_str(), t.wall_ms);
        }
        const auto solve = [](const char* name, const ops::LaplaceReport& r, bool reused) {
            if (reused) ImGui::Text("%s: reused", name);
            else if (r.free_pixels != 0) ImGui::Text("%s: %d cycles, residual %.1e", name, r.iterations, r.relative_residual);
        };
        solve("normals", shown->stats.normals, shown->stats.normals_reused);
        solve("rounding", shown->stats.rounding, shown->stats.rounding_reused);
    }
    ImGui::End();
}

void timeline_panel(Session& s, const FrameWorker::Status& st, const Frame* latest, bool ready, int ww, int wh)
{
    ImGui::SetNextWindowPos(ImVec2(0.0f, static_cast<float>(wh - kPanelHeight)));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(ww), static_cast<float>(kPanelHeight)));
    ImGui::Begin("timeline", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
    if (ImGui::Button(s.playing ? "Pause" : "Play")) s.playing = !s.playing;
    ImGui::SameLine();
    if (ImGui::Button("|<")) s.target = 1;
    ImGui::SameLine();
    if (ImGui::Button("<")) s.target = s.current - 1;
    ImGui::SameLine();
    if (ImGui::Button(">")) s.target = s.current + 1;
    ImGui::SameLine();
    if (ImGui::Button(">|")) s.target = s.frames;
    ImGui::SameLine();
    int slider = s.current;
    ImGui::SetNextItemWidth(std::max(80.0f, static_cast<float>(ww) - 330.0f));
    if (ImGui::SliderInt("##frame", &slider, 1, s.frames, "frame %d")) s.target = slider;
    ImGui::SameLine();
    ImGui::Text("%d/%d  %.0f fps", s.current, s.frames, static_cast<double>(s.scene.fps));
    if (!st.error.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "error: %s", st.error.c_str());
    } else if (ready) {
        ImGui::Text("frame %d: %s", s.current, stage_summary(latest->stats).c_str());
    } else {
        ImGui::Text("frame %d: computing (%s)...", s.current, st.computing == s.current ? st.stage.c_str() : "queued");
    }
    ImGui::Text("rendered %d/%d frames with these settings%s%s", st.ready, s.frames, st.computing ? "; working on frame " : "",
                st.computing ? std::to_string(st.computing).c_str() : "");
    ImGui::End();
}

void computing_note(int current)
{
    ImGui::SetNextWindowPos(ImVec2(8.0f, 8.0f));
    ImGui::SetNextWindowBgAlpha(0.6f);
    ImGui::Begin("computing", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                           ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoInputs);
    ImGui::Text("computing frame %d", current);
    ImGui::End();
}

}  // namespace celkit::viewer
