// The bundled character sample's scene (sample_scene.hpp).
#include "sample_scene.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "celkit/core/error.hpp"

namespace celkit::sample {

namespace {

const char* const label_names[label_count] = {"paper", "skin", "hair", "shirt", "sleeve", "trousers", "shoes", "ball"};

struct SampleScribble {
    int label;
    std::vector<Vec2> points;
    double width;
    bool sloppy = false;  // crosses a line on purpose (LazyBrush cuts it off there)
};

// Frame 1 coordinates (the rest pose).
std::vector<SampleScribble> sample_scribbles()
{
    return {
        {paper, {{30, 12}, {690, 12}, {690, 560}, {30, 560}, {30, 60}}, 4},
        {hair, {{352, 66}, {384, 63}}, 4},
        {skin, {{318, 140}, {322, 168}}, 4},  // face
        {skin, {{291, 154}, {292, 160}}, 3},  // ears
        {skin, {{434, 154}, {433, 160}}, 3},
        {skin, {{229, 356}, {236, 358}}, 3},  // hands
        {skin, {{484, 358}, {491, 356}}, 3},
        {shirt, {{340, 236}, {348, 296}}, 5},
        {shirt, {{328, 318}, {346, 342}}, 4},
        {sleeve, {{286, 240}, {266, 286}, {254, 318}}, 4},
        {sleeve, {{418, 232}, {456, 288}, {467, 322}}, 4},
        {trousers, {{330, 400}, {332, 440}}, 4},
        {trousers, {{392, 400}, {390, 440}}, 4},
        {trousers, {{340, 398}, {344, 362}}, 3, true},  // sloppy: runs 8 px up into the shirt
        {shoes, {{290, 506}, {312, 508}}, 4},
        {shoes, {{398, 508}, {420, 506}}, 4},
        {ball, {{208, 396}, {230, 412}}, 5},
    };
}

struct SampleDepth {
    std::vector<Vec2> points;  // front, back; or the equal points
    std::vector<int> labels;   // the label of each point's region (checked against the drawing)
    bool equal = false;
};

std::vector<SampleDepth> sample_depth()
{
    return {
        {{{440, 262}, {372, 250}}, {sleeve, shirt}},    // front sleeve in front of the shirt
        {{{345, 186}, {360, 225}}, {skin, shirt}},      // head in front of the shirt
        {{{306, 272}, {272, 270}}, {shirt, sleeve}},    // shirt in front of the back sleeve
        {{{232, 356}, {218, 410}}, {skin, ball}},       // back hand in front of the ball
        {{{468, 326}, {487, 358}}, {sleeve, skin}},     // front sleeve in front of the front hand
        {{{300, 506}, {330, 470}}, {shoes, trousers}},  // shoe in front of the trousers
        {{{369, 64}, {321, 150}}, {hair, skin}, true},  // hair and face at one depth
    };
}

std::string number(double v)
{
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", std::round(v * 10.0) / 10.0);
    return buffer;
}

std::string point_text(Vec2 p)
{
    return "[" + number(p.x) + ", " + number(p.y) + "]";
}

ScenePoint point(Vec2 p)
{
    return {static_cast<float>(p.x), static_cast<float>(p.y)};
}

std::vector<ScenePoint> points(const std::vector<Vec2>& pts)
{
    std::vector<ScenePoint> out;
    for (const Vec2 p : pts) out.push_back(point(p));
    return out;
}

Label label(const char* name, LabelKind kind)
{
    Label l;
    l.name = name;
    l.kind = kind;
    return l;
}

Label colour(const char* name, int rgb)
{
    Label l = label(name, LabelKind::color);
    for (int c = 0; c < 3; ++c) l.color[static_cast<std::size_t>(c)] = static_cast<float>((rgb >> (16 - 8 * c)) & 0xff) / 255.0f;
    return l;
}

Label texture(const char* name, const std::filesystem::path& dir, const char* file, float scale = 1.0f)
{
    Label l = label(name, LabelKind::texture);
    l.texture_name = file;
    l.texture = dir / file;
    l.scale = scale;
    return l;
}

}  // namespace

Scene sample_scene(const std::filesystem::path& dir)
{
    Scene s;
    s.base_dir = dir;
    for (int k = 1; k <= frame_count; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame%02d.png", k);
        s.frame_names.push_back(name);
        s.frames.push_back(dir / name);
    }
    s.labels = {label(label_names[paper], LabelKind::transparent),
                colour(label_names[skin], 0xf4c7a1),
                colour(label_names[hair], 0xa5522e),
                texture(label_names[shirt], dir, "textures/cloth.png"),
                texture(label_names[sleeve], dir, "textures/stripes.png"),
                texture(label_names[trousers], dir, "textures/noise.png"),
                colour(label_names[shoes], 0x5a3a2e),
                texture(label_names[ball], dir, "textures/dots.png", 0.75f)};
    for (const SampleScribble& in : sample_scribbles()) {
        Scribble sc;
        sc.label = in.label;
        sc.points = points(in.points);
        sc.width = static_cast<float>(in.width);
        s.scribbles.push_back(sc);
    }
    for (const SampleDepth& in : sample_depth()) {
        DepthConstraint d;
        if (in.equal) {
            d.kind = DepthKind::equal;
            d.equal = points(in.points);
        } else {
            d.front = point(in.points[0]);
            d.back = point(in.points[1]);
        }
        s.depth.push_back(d);
    }
    s.shading.light = {-0.4f, -0.5f, 0.77f};
    s.shading.ambient = 0.25f;
    s.rounding.strength = 0.5f;
    s.occlusion = {10.0f, 0.5f};
    s.fps = 12.0f;
    return s;
}

void check_scene_against(const Rendered& frame1)
{
    auto label_at = [&](Vec2 p) {
        return static_cast<int>(frame1.truth.at(static_cast<int>(p.x), static_cast<int>(p.y)));
    };
    for (const SampleScribble& s : sample_scribbles()) {
        if (s.sloppy) continue;
        for (std::size_t i = 0; i + 1 < s.points.size(); ++i)
            for (int k = 0; k <= 20; ++k) {
                const Vec2 p = s.points[i] + (s.points[i + 1] - s.points[i]) * (k / 20.0);
                if (label_at(p) != s.label || frame1.art.at(static_cast<int>(p.x), static_cast<int>(p.y)) < 0.9f)
                    throw InvalidArgument("scribble for " + std::string(label_names[s.label]) + " at " +
                                                  point_text(p) + " is not inside its region (found " +
                                                  label_names[label_at(p)] + ")");
            }
    }
    for (const SampleDepth& d : sample_depth())
        for (std::size_t i = 0; i < d.points.size(); ++i) {
            const Vec2 p = d.points[i];
            if (label_at(p) != d.labels[i] || frame1.art.at(static_cast<int>(p.x), static_cast<int>(p.y)) < 0.9f)
                throw InvalidArgument("depth point " + point_text(p) + " is not inside a " +
                                              label_names[d.labels[i]] + " region (found " + label_names[label_at(p)] +
                                              ")");
        }
}

}  // namespace celkit::sample
