// The script's actions applied to a running window (actions.hpp), and saving the edited scene.
#include "actions.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <string>

namespace celkit::viewer {

void save(Editor& ed, const std::filesystem::path& scene_file, const std::filesystem::path& file)
{
    if (file.empty() && ed.read_only) {
        ed.message = "the bundled sample is not saved over: open a copy of it to keep edits";
        return;
    }
    const std::filesystem::path target = file.empty() ? scene_file : file;
    save_scene(rebase_scene(ed.scene, std::filesystem::absolute(target).parent_path()), target);
    ed.message = "saved " + target.string();
}

bool apply_action(const Action& a, Session& session, GLFWwindow* window)
{
    render::RenderSettings& s = session.look.settings;
    Editor& ed = session.ed;
    FrameWorker& worker = session.worker;
    const int current = session.current;
    switch (a.kind) {
        case Action::Kind::resize:
            glfwSetWindowSize(window, static_cast<int>(a.values[0]), static_cast<int>(a.values[1]));
            return true;
        case Action::Kind::scribble: {
            Scribble sc;
            for (std::size_t i = 0; i < ed.scene.labels.size(); ++i)
                if (ed.scene.labels[i].name == a.name) sc.label = static_cast<int>(i);
            for (std::size_t i = 0; i + 1 < a.values.size(); i += 2) sc.points.push_back({a.values[i], a.values[i + 1]});
            sc.frame = current;
            ed.scene.scribbles.push_back(sc);
            worker.edit(ed.scene, current);
            return true;
        }
        case Action::Kind::depth: {
            DepthConstraint c;
            c.front = {a.values[0], a.values[1]};
            c.back = {a.values[2], a.values[3]};
            ed.scene.depth.push_back(c);
            worker.edit(ed.scene, 1);
            return true;
        }
        case Action::Kind::save: save(ed, session.scene_file, a.name); return true;
        case Action::Kind::frame: session.target = static_cast<int>(a.values[0]); return true;
        case Action::Kind::pass:
            for (int p = 0; p < IM_ARRAYSIZE(kPassNames); ++p)
                if (a.name == std::string(kPassNames[p]).substr(0, a.name.size())) session.look.pass = static_cast<Pass>(p);
            return true;
        case Action::Kind::layer: {
            const bool on = a.values[0] != 0.0f;
            render::Layers& l = s.layers;
            bool* flag = a.name == "color" ? &l.color : a.name == "texture" ? &l.texture : a.name == "shading" ? &l.shading
                       : a.name == "rounding" ? &l.rounding : a.name == "occlusion" ? &l.occlusion : &l.lines;
            *flag = on;
            return true;
        }
        case Action::Kind::light: s.shading.light = {a.values[0], a.values[1], a.values[2]}; return true;
        case Action::Kind::ambient: s.shading.ambient = a.values[0]; return true;
        case Action::Kind::rounding: s.rounding.strength = a.values[0]; return true;
        case Action::Kind::occlusion: s.occlusion = {a.values[0], a.values[1]}; return true;
        default: return false;
    }
}

}  // namespace celkit::viewer
