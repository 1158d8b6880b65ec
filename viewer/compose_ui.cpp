// The composition mode's panel and overlay (compose_ui.hpp).
#include "compose_ui.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <iterator>

#include "panels.hpp"

namespace celkit::viewer {

namespace {

const char* mode_name(compose::Mode m)
{
    return m == compose::Mode::uniform ? "uniform" : m == compose::Mode::warp ? "warp" : "rigid";
}

// The fragments' list: raise, lower, duplicate, delete, and "source" (the next fragment from its source).
void fragment_list(ComposeEditor& ed, ComposeUi& ui)
{
    const auto& fragments = ed.doc().composition.fragments;
    if (fragments.empty()) ImGui::TextDisabled("none yet: select, place, then Add");
    for (int i = static_cast<int>(fragments.size()) - 1; i >= 0; --i) {  // top first, as they lie
        const compose::FragmentSpec& f = fragments[static_cast<std::size_t>(i)];
        ImGui::PushID(i);
        ImGui::Text("%d %s (%s)", i + 1, f.source.filename().string().c_str(), mode_name(f.mode));
        const std::size_t k = static_cast<std::size_t>(i);
        if (ImGui::SmallButton("up") && k + 1 < fragments.size())
            ed.edit([&](ComposeDoc& d) { std::swap(d.composition.fragments[k], d.composition.fragments[k + 1]); });
        ImGui::SameLine();
        if (ImGui::SmallButton("down") && k > 0)
            ed.edit([&](ComposeDoc& d) { std::swap(d.composition.fragments[k], d.composition.fragments[k - 1]); });
        ImGui::SameLine();
        if (ImGui::SmallButton("duplicate"))
            ed.edit([&](ComposeDoc& d) {
                d.composition.fragments.insert(d.composition.fragments.begin() + static_cast<std::ptrdiff_t>(k) + 1,
                                               d.composition.fragments[k]);
            });
        ImGui::SameLine();
        if (ImGui::SmallButton("delete"))
            ed.edit([&](ComposeDoc& d) { d.composition.fragments.erase(d.composition.fragments.begin() + static_cast<std::ptrdiff_t>(k)); });
        ImGui::SameLine();
        if (ImGui::SmallButton("source")) {
            std::snprintf(ui.source_text, sizeof ui.source_text, "%s", f.source.string().c_str());  // its file
            ui.load_requested = true;
        }
        ImGui::PopID();
    }
}

}  // namespace

void compose_panel(ComposeUi& ui, ComposeEditor& ed, const ComposeView& view, int ww, int wh)
{
    ImGui::SetNextWindowPos(ImVec2(static_cast<float>(ww - kControlsWidth), 0.0f));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kControlsWidth), static_cast<float>(std::max(1, wh))));
    ImGui::Begin("composition", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    const compose::FragmentSpec& draft = ed.doc().draft;

    section("source");
    ImGui::SetNextItemWidth(200.0f);
    if (ImGui::InputText("##source", ui.source_text, sizeof ui.source_text, ImGuiInputTextFlags_EnterReturnsTrue))
        ui.load_requested = true;
    ImGui::SameLine();
    if (ImGui::Button("load")) ui.load_requested = true;

    section("tool (left drag)");
    int tool = static_cast<int>(ui.tool);
    static const char* tools[] = {"points", "scribble", "curve", "force", "cut", "source scribble", "target scribble", "move"};
    for (int i = 0; i < static_cast<int>(std::size(tools)); ++i) {
        if (i % 3 != 0) ImGui::SameLine();
        ImGui::RadioButton(tools[i], &tool, i);
    }
    ui.tool = static_cast<ComposeTool>(tool);
    ImGui::Checkbox("closed curve", &ui.closed_curve);
    ImGui::SameLine();
    if (ImGui::Button("clear selection"))
        ed.edit([](ComposeDoc& d) { d.draft.select = {}; });

    section("placement");
    int mode = static_cast<int>(draft.mode);
    bool changed = ImGui::RadioButton("uniform", &mode, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("warp", &mode, 1);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("rigid", &mode, 2);
    if (changed) ed.edit([&](ComposeDoc& d) { d.draft.mode = static_cast<compose::Mode>(mode); });
    if (draft.mode == compose::Mode::rigid) {
        compose::RigidTransform t = draft.transform;
        bool moved = ImGui::SliderFloat("rotate", &t.rotate, -180.0f, 180.0f, "%.1f deg");
        moved |= ImGui::SliderFloat("scale", &t.scale, 0.1f, 4.0f, "%.3f", ImGuiSliderFlags_Logarithmic);
        moved |= ImGui::Checkbox("flip", &t.flip);
        ImGui::SameLine();
        moved |= ImGui::Checkbox("mirror", &t.mirror);
        ImGui::SameLine();
        if (ImGui::Button("reset")) t = {}, moved = true;
        ImGui::Text("translate %.1f %.1f", static_cast<double>(t.translate[0]), static_cast<double>(t.translate[1]));
        ImGui::TextDisabled("move tool (canvas): drag moves,");
        ImGui::TextDisabled("Shift+drag rotates, Ctrl+drag scales");
        if (moved) ed.edit([&](ComposeDoc& d) { d.draft.transform = t; }, "transform panel");
    } else {
        ImGui::Text("scribbles: source %zu, target %zu points", draft.scribble_source.size(), draft.scribble_target.size());
    }
    if (ImGui::Button("add fragment (Enter)")) {
        try {
            ed.add();
            ui.message = "fragment added";
        } catch (const std::exception& e) {
            ui.message = e.what();
        }
    }

    section("fragments (top first)");
    fragment_list(ed, ui);

    section("file");
    if (ImGui::Button("undo") && !ed.undo()) ui.message = "nothing to undo";
    ImGui::SameLine();
    if (ImGui::Button("redo") && !ed.redo()) ui.message = "nothing to redo";
    ImGui::SameLine();
    if (ImGui::Button("save")) ui.save_requested = true;
    ImGui::SameLine();
    if (ImGui::Button("export SVG")) ui.export_requested = true;
    ImGui::TextWrapped("%s", ed.file().filename().string().c_str());

    section("status");
    if (!view.stage.empty()) ImGui::TextWrapped("working: %s", view.stage.c_str());
    if (!view.fatal.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", view.fatal.c_str());
    if (!view.error.empty()) ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "%s", view.error.c_str());
    if (!ui.message.empty()) ImGui::TextWrapped("%s", ui.message.c_str());
    if (!view.exported.empty()) ImGui::TextWrapped("%s", view.exported.c_str());
    if (ui.last_highlight_ms >= 0.0) ImGui::Text("selection on screen after %.0f ms", ui.last_highlight_ms);
    if (ui.last_outline_ms >= 0.0) ImGui::Text("its outline after %.0f ms", ui.last_outline_ms);
    if (ui.last_canvas_ms >= 0.0) ImGui::Text("canvas on screen after %.0f ms", ui.last_canvas_ms);
    ImGui::End();
}

void compose_overlay(const ComposeUi& ui, const ComposeEditor& ed, const SourcePane* shown)
{
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const View& v = ui.view;
    const float pane_x = static_cast<float>(ui.canvas_w + kPaneGap);
    auto at = [&](const ops::Point2& p, bool pane) {
        return ImVec2(v.offset_x + v.zoom * (p[0] + (pane ? pane_x : 0.0f)), v.offset_y + v.zoom * p[1]);
    };
    auto line = [&](const std::vector<ops::Point2>& pts, bool pane, ImU32 colour, float width, bool closed = false) {
        if (pts.size() == 1) dl->AddCircleFilled(at(pts[0], pane), 3.0f, colour);
        for (std::size_t i = 1; i < pts.size(); ++i) dl->AddLine(at(pts[i - 1], pane), at(pts[i], pane), colour, width);
        if (closed && pts.size() > 2) dl->AddLine(at(pts.back(), pane), at(pts.front(), pane), colour, width);
    };
    const compose::FragmentSpec& d = ed.doc().draft;
    const ImU32 select = IM_COL32(60, 140, 255, 230), cut = IM_COL32(255, 60, 60, 230);
    for (const auto& p : d.select.points) dl->AddCircleFilled(at(p, true), 4.0f, d.select.force ? cut : select);
    for (const auto& s : d.select.scribbles) line(s, true, select, 2.0f);
    line(d.select.curve, true, select, 2.0f, d.select.closed);
    for (const auto& c : d.select.cuts) line(c, true, cut, 2.0f);
    if (d.mode != compose::Mode::rigid) {
        line(d.scribble_source, true, IM_COL32(40, 200, 80, 255), 3.0f);
        line(d.scribble_target, false, IM_COL32(230, 40, 200, 255), 3.0f);
    }
    // The rigid draft's handle: where its source bounding box lands (the move tool drags it).
    if (d.mode == compose::Mode::rigid && shown && shown->extracted && shown->path == d.source) {
        const auto& b = shown->extracted->bounds;
        const ops::InverseWarp warp = compose::fragment_warp(d, b, {});
        const ops::Point2 corners[4] = {{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}};
        ImVec2 q[4];
        for (int k = 0; k < 4; ++k) q[k] = at(ops::forward_map(warp, {}, corners[k]), false);
        const ImU32 handle = IM_COL32(255, 200, 40, 230);
        dl->AddPolyline(q, 4, handle, ImDrawFlags_Closed, 1.5f);
        dl->AddCircleFilled(at(ops::forward_map(warp, {}, {0.5f * (b[0] + b[2]), 0.5f * (b[1] + b[3])}), false), 4.0f, handle);
    }
    const bool on_canvas = ui.tool == ComposeTool::target_scribble || ui.tool == ComposeTool::move;
    if (ui.tool != ComposeTool::move) line(ui.stroke, !on_canvas, IM_COL32(255, 255, 255, 220), 1.5f);
}

}  // namespace celkit::viewer
