// Scene files written back (core/scene.hpp): the canonical writer, save_scene and rebase_scene.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "core/json_read.hpp"
#include "core/json_write.hpp"

namespace celkit {
namespace {

using namespace json_read;
using namespace json_write;

ordered point_json(const ScenePoint& p)
{
    return ordered::array({tidy(p.x), tidy(p.y)});
}

}  // namespace

std::string scene_to_json(const Scene& scene)
{
    if (scene.frame_names.size() != scene.frames.size())
        throw InvalidArgument("scene: frame_names has " + std::to_string(scene.frame_names.size()) +
                              " entries but frames has " + std::to_string(scene.frames.size()));
    ordered root = ordered::object();
    root["frames"] = scene.frame_names;
    ordered labels = ordered::array();
    for (const Label& label : scene.labels) {
        ordered l = ordered::object();
        l["name"] = label.name;
        switch (label.kind) {
            case LabelKind::transparent:
                l["transparent"] = true;
                break;
            case LabelKind::color:
                l["color"] = color_text(label.color);
                if (!label.gradient.empty()) {
                    ordered stops = ordered::array();
                    for (const GradientStop& g : label.gradient)
                        stops.push_back(ordered{{"point", point_json(g.point)}, {"color", color_text(g.color)}});
                    l["gradient"] = std::move(stops);
                }
                break;
            case LabelKind::texture:
                l["texture"] = label.texture_name;
                l["scale"] = tidy(label.scale);
                l["rotation"] = tidy(label.rotation);
                l["offset"] = {tidy(label.offset[0]), tidy(label.offset[1])};
                break;
        }
        labels.push_back(std::move(l));
    }
    root["labels"] = std::move(labels);

    ordered scribbles = ordered::array();
    for (std::size_t i = 0; i < scene.scribbles.size(); ++i) {
        const Scribble& s = scene.scribbles[i];
        if (s.label < 0 || static_cast<std::size_t>(s.label) >= scene.labels.size())
            fail(key_path(index_path("scribbles", i), "label"), "index " + std::to_string(s.label) +
                                                                    " is not a label (" +
                                                                    std::to_string(scene.labels.size()) + " labels)");
        ordered points = ordered::array();
        for (const ScenePoint& p : s.points) points.push_back(point_json(p));
        ordered o = ordered::object();
        o["label"] = scene.labels[static_cast<std::size_t>(s.label)].name;
        o["points"] = std::move(points);
        o["width"] = tidy(s.width);
        o["hard"] = s.hard;
        o["frame"] = s.frame;
        scribbles.push_back(std::move(o));
    }
    root["scribbles"] = std::move(scribbles);

    ordered depth = ordered::array();
    for (const DepthConstraint& d : scene.depth) {
        ordered o = ordered::object();
        if (d.kind == DepthKind::front_back) {
            o["front"] = point_json(d.front);
            o["back"] = point_json(d.back);
        } else {
            ordered points = ordered::array();
            for (const ScenePoint& p : d.equal) points.push_back(point_json(p));
            o["equal"] = std::move(points);
        }
        depth.push_back(std::move(o));
    }
    root["depth"] = std::move(depth);

    root["shading"] = {
        {"light", {tidy(scene.shading.light[0]), tidy(scene.shading.light[1]), tidy(scene.shading.light[2])}},
        {"ambient", tidy(scene.shading.ambient)}};
    if (!scene.shading.envmap_name.empty()) root["shading"]["envmap"] = scene.shading.envmap_name;
    root["rounding"] = {{"strength", tidy(scene.rounding.strength)}};
    root["occlusion"] = {{"radius", tidy(scene.occlusion.radius)}, {"strength", tidy(scene.occlusion.strength)}};

    ordered pins = ordered::array();
    for (const Pin& p : scene.pins)
        pins.push_back({{"frame", p.frame}, {"from", point_json(p.from)}, {"to", point_json(p.to)}});
    root["pins"] = std::move(pins);
    root["fps"] = tidy(scene.fps);

    try {
        return pretty(root) + "\n";
    } catch (const ordered::exception& e) {  // a name or path that is not valid UTF-8
        throw InvalidArgument(std::string("scene: cannot write as JSON: ") + e.what());
    }
}

void save_scene(const Scene& scene, const std::filesystem::path& file)
{
    const std::string text = scene_to_json(scene);
    io::write_file_atomic(file, std::as_bytes(std::span(text.data(), text.size())));
}

Scene rebase_scene(const Scene& scene, const std::filesystem::path& dir)
{
    namespace fs = std::filesystem;
    const fs::path to = fs::weakly_canonical(fs::absolute(dir));
    auto rename = [&](std::string& name, fs::path& resolved) {
        if (name.empty() || fs::path(name).is_absolute()) return;
        name = fs::weakly_canonical(fs::absolute(resolved)).lexically_relative(to).generic_string();
        resolved = to / name;
    };
    Scene out = scene;
    for (std::size_t i = 0; i < out.frames.size(); ++i) rename(out.frame_names[i], out.frames[i]);
    for (Label& l : out.labels) rename(l.texture_name, l.texture);
    rename(out.shading.envmap_name, out.shading.envmap);
    out.base_dir = to;
    return out;
}

}  // namespace celkit
