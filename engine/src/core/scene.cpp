// Scene files: JSON parsing (nlohmann-json) with validation that names the JSON path of every problem,
// and the frame-bounds check of the points (the writer is scene_write.cpp). The format is in
// core/scene.hpp.
#include "celkit/core/scene.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <span>
#include <system_error>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "core/json_read.hpp"

namespace celkit {
namespace {

using namespace json_read;

ScenePoint point_at(const json& j, const std::string& path)
{
    const auto p = pair_at(j, path);
    return {p[0], p[1]};
}

std::vector<ScenePoint> points_at(const json& j, const std::string& path, std::size_t min_count)
{
    std::vector<ScenePoint> points;
    for (const auto& p : pairs_at(j, path, min_count)) points.push_back({p[0], p[1]});
    return points;
}

Label parse_label(const json& j, const std::string& path, const std::filesystem::path& base_dir)
{
    object_at(j, path, {"name", "transparent", "color", "gradient", "texture", "scale", "rotation", "offset"});
    Label label;
    if (!j.contains("name")) fail(path, "missing \"name\"");
    label.name = string_at(j["name"], key_path(path, "name"));
    if (label.name.empty()) fail(key_path(path, "name"), "must not be empty");

    const bool transparent = j.contains("transparent") && bool_at(j["transparent"], key_path(path, "transparent"));
    const int kinds = int(transparent) + int(j.contains("color")) + int(j.contains("texture"));
    if (kinds != 1)
        fail(path, std::string(kinds == 0 ? "needs" : "must have only") +
                       " one of \"transparent\": true, \"color\" or \"texture\"");
    for (const char* key : {"scale", "rotation", "offset"})
        if (j.contains(key) && !j.contains("texture")) fail(key_path(path, key), "only allowed with \"texture\"");
    if (j.contains("gradient") && !j.contains("color")) fail(key_path(path, "gradient"), "only allowed with \"color\"");

    if (transparent) {
        label.kind = LabelKind::transparent;
    } else if (j.contains("color")) {
        label.kind = LabelKind::color;
        label.color = color_at(j["color"], key_path(path, "color"));
        if (j.contains("gradient")) {
            const std::string gpath = key_path(path, "gradient");
            const json& stops = array_at(j["gradient"], gpath, false);
            for (std::size_t i = 0; i < stops.size(); ++i) {
                const std::string spath = index_path(gpath, i);
                object_at(stops[i], spath, {"point", "color"});
                if (!stops[i].contains("point")) fail(spath, "missing \"point\"");
                if (!stops[i].contains("color")) fail(spath, "missing \"color\"");
                label.gradient.push_back(
                    {point_at(stops[i]["point"], key_path(spath, "point")), color_at(stops[i]["color"], key_path(spath, "color"))});
            }
        }
    } else {
        label.kind = LabelKind::texture;
        label.texture_name = file_at(j["texture"], key_path(path, "texture"));
        label.texture = base_dir / label.texture_name;
        if (j.contains("scale"))
            label.scale = range_at(j["scale"], key_path(path, "scale"), 1.0f / kMaxTextureScale, kMaxTextureScale);
        if (j.contains("rotation")) label.rotation = number_at(j["rotation"], key_path(path, "rotation"));
        if (j.contains("offset")) {
            const std::string opath = key_path(path, "offset");
            const json& o = j["offset"];
            pair_at(o, opath);  // the shape first
            label.offset = {range_at(o[0], index_path(opath, 0), -kMaxTextureOffset, kMaxTextureOffset),
                            range_at(o[1], index_path(opath, 1), -kMaxTextureOffset, kMaxTextureOffset)};
        }
    }
    return label;
}

Scribble parse_scribble(const json& j, const std::string& path, const std::vector<Label>& labels, std::size_t frame_count)
{
    object_at(j, path, {"label", "points", "width", "hard", "frame"});
    Scribble s;
    if (!j.contains("label")) fail(path, "missing \"label\"");
    const std::string& name = string_at(j["label"], key_path(path, "label"));
    s.label = -1;
    for (std::size_t i = 0; i < labels.size() && s.label < 0; ++i)
        if (labels[i].name == name) s.label = static_cast<int>(i);
    if (s.label < 0) fail(key_path(path, "label"), "no label named " + quote_text(name));
    if (!j.contains("points")) fail(path, "missing \"points\"");
    s.points = points_at(j["points"], key_path(path, "points"), 1);
    if (j.contains("width")) s.width = positive_at(j["width"], key_path(path, "width"));
    if (j.contains("hard")) s.hard = bool_at(j["hard"], key_path(path, "hard"));
    if (j.contains("frame")) {
        s.frame = integer_at(j["frame"], key_path(path, "frame"));
        if (s.frame < 1 || static_cast<std::size_t>(s.frame) > frame_count)
            fail(key_path(path, "frame"), "must be in 1.." + std::to_string(frame_count) + " (got " + std::to_string(s.frame) + ")");
    }
    return s;
}

DepthConstraint parse_depth(const json& j, const std::string& path)
{
    object_at(j, path, {"front", "back", "equal"});
    DepthConstraint d;
    const bool pair = j.contains("front") || j.contains("back");
    if (pair == j.contains("equal"))
        fail(path, pair ? "has both \"front\"/\"back\" and \"equal\"; give one"
                        : "needs \"front\" and \"back\", or \"equal\"");
    if (pair) {
        if (!j.contains("front")) fail(path, "has \"back\" but no \"front\"");
        if (!j.contains("back")) fail(path, "has \"front\" but no \"back\"");
        d.kind = DepthKind::front_back;
        d.front = point_at(j["front"], key_path(path, "front"));
        d.back = point_at(j["back"], key_path(path, "back"));
    } else {
        d.kind = DepthKind::equal;
        d.equal = points_at(j["equal"], key_path(path, "equal"), 2);
    }
    return d;
}

Pin parse_pin(const json& j, const std::string& path, std::size_t frame_count)
{
    object_at(j, path, {"frame", "from", "to"});
    Pin pin;
    for (const char* key : {"frame", "from", "to"})
        if (!j.contains(key)) fail(path, std::string("missing \"") + key + "\"");
    pin.frame = integer_at(j["frame"], key_path(path, "frame"));
    if (pin.frame < 2 || static_cast<std::size_t>(pin.frame) > frame_count)
        fail(key_path(path, "frame"), "must be in 2.." + std::to_string(frame_count) +
                                          " (frame 1 is the reference; got " + std::to_string(pin.frame) + ")");
    pin.from = point_at(j["from"], key_path(path, "from"));
    pin.to = point_at(j["to"], key_path(path, "to"));
    return pin;
}

Scene parse_document(const json& root, const std::filesystem::path& base_dir)
{
    object_at(root, "", {"frames", "labels", "scribbles", "depth", "shading", "rounding", "occlusion", "pins", "fps"});
    Scene scene;
    scene.base_dir = base_dir;
    for (const char* key : {"frames", "labels"})
        if (!root.contains(key)) fail("top level", std::string("missing \"") + key + "\"");

    const json& frames = array_at(root["frames"], "frames", false);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        scene.frame_names.push_back(file_at(frames[i], index_path("frames", i)));
        scene.frames.push_back(base_dir / scene.frame_names.back());
    }

    const json& labels = array_at(root["labels"], "labels", true);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const std::string path = index_path("labels", i);
        scene.labels.push_back(parse_label(labels[i], path, base_dir));
        for (std::size_t k = 0; k + 1 < scene.labels.size(); ++k)
            if (scene.labels[k].name == scene.labels.back().name)
                fail(key_path(path, "name"), "duplicate label name " + quote_text(scene.labels[k].name) +
                                                 " (also labels[" + std::to_string(k) + "])");
    }

    if (root.contains("scribbles")) {
        const json& scribbles = array_at(root["scribbles"], "scribbles", true);
        for (std::size_t i = 0; i < scribbles.size(); ++i)
            scene.scribbles.push_back(parse_scribble(scribbles[i], index_path("scribbles", i), scene.labels, scene.frames.size()));
    }
    if (root.contains("depth")) {
        const json& depth = array_at(root["depth"], "depth", true);
        for (std::size_t i = 0; i < depth.size(); ++i)
            scene.depth.push_back(parse_depth(depth[i], index_path("depth", i)));
    }
    if (root.contains("shading")) {
        const json& j = object_at(root["shading"], "shading", {"light", "ambient", "envmap"});
        if (j.contains("light")) {
            const json& light = j["light"];
            if (!light.is_array() || light.size() != 3)
                fail("shading.light", std::string("expected [x, y, z], got ") +
                                          (light.is_array() ? "an array of " + std::to_string(light.size())
                                                            : std::string(light.type_name())));
            double length2 = 0.0;
            for (std::size_t c = 0; c < 3; ++c) {
                scene.shading.light[c] = number_at(light[c], index_path("shading.light", c));
                length2 += double(scene.shading.light[c]) * double(scene.shading.light[c]);
            }
            if (!(length2 > 0.0)) fail("shading.light", "must not be the zero vector");
            // The shader normalises in 32-bit floats: the length must neither underflow nor overflow.
            const auto& l = scene.shading.light;
            const float length = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
            if (!(length >= 1e-6f && length <= 1e6f))
                fail("shading.light", "length " + float_text(static_cast<float>(std::sqrt(length2))) +
                                          " is too far from 1 to normalise in 32-bit floats (use 1e-6 to 1e6)");
        }
        if (j.contains("ambient")) scene.shading.ambient = range_at(j["ambient"], "shading.ambient", 0.0f, 1.0f);
        if (j.contains("envmap")) {
            scene.shading.envmap_name = file_at(j["envmap"], "shading.envmap");
            scene.shading.envmap = base_dir / scene.shading.envmap_name;
        }
    }
    if (root.contains("rounding")) {
        const json& j = object_at(root["rounding"], "rounding", {"strength"});
        if (j.contains("strength")) {
            // Heights are strength x inradius, squared in the weights: 1000 keeps them finite for any frame.
            scene.rounding.strength = range_at(j["strength"], "rounding.strength", 0.0f, kMaxRoundingStrength);
        }
    }
    if (root.contains("occlusion")) {
        const json& j = object_at(root["occlusion"], "occlusion", {"radius", "strength"});
        // The occlusion blurs depth with sigma = radius / 2, within the filters' sigma range.
        if (j.contains("radius"))
            scene.occlusion.radius = range_at(j["radius"], "occlusion.radius", kMinOcclusionRadius, kMaxOcclusionRadius);
        if (j.contains("strength"))
            scene.occlusion.strength = range_at(j["strength"], "occlusion.strength", 0.0f, 1.0f);
    }
    if (root.contains("pins")) {
        const json& pins = array_at(root["pins"], "pins", true);
        for (std::size_t i = 0; i < pins.size(); ++i)
            scene.pins.push_back(parse_pin(pins[i], index_path("pins", i), scene.frames.size()));
    }
    if (root.contains("fps")) scene.fps = positive_at(root["fps"], "fps");
    return scene;
}

void check_inside(const ScenePoint& p, const std::string& path, int width, int height)
{
    if (!(p.x >= 0.0f && p.x < float(width) && p.y >= 0.0f && p.y < float(height)))
        fail(path, "(" + float_text(p.x) + ", " + float_text(p.y) + ") is outside frame 1 (" + std::to_string(width) +
                       "x" + std::to_string(height) + ")");
}

}  // namespace

Scene parse_scene(std::string_view json_text, const std::filesystem::path& base_dir)
{
    const json root = parse_text(json_text);
    return parse_document(root, base_dir);
}

Scene load_scene(const std::filesystem::path& file)
{
    const std::string name = file.string();
    const std::string text = read_text_file(file, "scene file");

    const std::filesystem::path base_dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    Scene scene;
    try {
        scene = parse_scene(text, base_dir);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(name + ": " + e.what());
    }

    const auto require = [&](const std::filesystem::path& path, const std::string& written,
                             const std::string& json_path) {
        std::error_code exists_ec;
        if (std::filesystem::is_directory(path, exists_ec))
            throw IoError(name + ": " + json_path + ": " + quote_text(written) + " is a directory, not an image file");
        if (!std::filesystem::is_regular_file(path, exists_ec))
            throw IoError(name + ": " + json_path + ": file " + quote_text(written) + " not found (relative to " +
                          base_dir.string() + ")");
    };
    for (std::size_t i = 0; i < scene.frames.size(); ++i)
        require(scene.frames[i], scene.frame_names[i], index_path("frames", i));
    for (std::size_t i = 0; i < scene.labels.size(); ++i)
        if (scene.labels[i].kind == LabelKind::texture)
            require(scene.labels[i].texture, scene.labels[i].texture_name,
                    key_path(index_path("labels", i), "texture"));
    if (!scene.shading.envmap_name.empty()) require(scene.shading.envmap, scene.shading.envmap_name, "shading.envmap");
    return scene;
}

void check_points_inside(const Scene& scene, int width, int height)
{
    if (width <= 0 || height <= 0)
        throw InvalidArgument("check_points_inside: frame size must be positive (got " + std::to_string(width) + "x" +
                              std::to_string(height) + ")");
    for (std::size_t i = 0; i < scene.labels.size(); ++i)
        for (std::size_t k = 0; k < scene.labels[i].gradient.size(); ++k)
            check_inside(scene.labels[i].gradient[k].point,
                         key_path(index_path(key_path(index_path("labels", i), "gradient"), k), "point"), width, height);
    // A brush wider than the frame's diagonal covers it all many times over: a typo, refused before it
    // reaches a pixel radius (4.3e9 px overflowed and the scribble was silently dropped).
    const double diagonal = std::hypot(double(width), double(height));
    for (std::size_t i = 0; i < scene.scribbles.size(); ++i) {
        for (std::size_t k = 0; k < scene.scribbles[i].points.size(); ++k)
            check_inside(scene.scribbles[i].points[k], index_path(key_path(index_path("scribbles", i), "points"), k),
                         width, height);
        if (double(scene.scribbles[i].width) > diagonal)
            fail(key_path(index_path("scribbles", i), "width"),
                 float_text(scene.scribbles[i].width) + " px is wider than frame 1 (" + std::to_string(width) + "x" +
                     std::to_string(height) + ", diagonal " + std::to_string(static_cast<int>(std::ceil(diagonal))) +
                     " px)");
    }
    for (std::size_t i = 0; i < scene.depth.size(); ++i) {
        const DepthConstraint& d = scene.depth[i];
        const std::string path = index_path("depth", i);
        if (d.kind == DepthKind::front_back) {
            check_inside(d.front, key_path(path, "front"), width, height);
            check_inside(d.back, key_path(path, "back"), width, height);
        } else {
            for (std::size_t k = 0; k < d.equal.size(); ++k)
                check_inside(d.equal[k], index_path(key_path(path, "equal"), k), width, height);
        }
    }
    for (std::size_t i = 0; i < scene.pins.size(); ++i) {
        check_inside(scene.pins[i].from, key_path(index_path("pins", i), "from"), width, height);
        check_inside(scene.pins[i].to, key_path(index_path("pins", i), "to"), width, height);
    }
}

}  // namespace celkit
