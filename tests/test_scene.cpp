// Tests of the scene file format (core/scene.hpp): the example of the format parsed value by value,
// defaults, parse -> write -> parse round trips, every rejection with the JSON path in its message,
// load_scene's file checks, the frame-bounds check, and a mutation fuzz loop that must only ever throw
// celkit errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "celkit/core/error.hpp"
#include "celkit/core/scene.hpp"

namespace fs = std::filesystem;
using namespace celkit;

namespace {

const char* const example = R"({
  "frames": ["lineart.png"],
  "labels": [
    {"name": "paper", "transparent": true},
    {"name": "skin",  "color": "#f2c9a0"},
    {"name": "shirt", "texture": "textures/cloth.png", "scale": 1.0, "rotation": 0, "offset": [0, 0]}
  ],
  "scribbles": [{"label": "skin", "points": [[120, 80], [140, 95]], "width": 3, "hard": false}],
  "depth":     [{"front": [130, 90], "back": [300, 40]}, {"equal": [[10, 10], [20, 30]]}],
  "shading":   {"light": [0.4, 0.5, 0.77], "ambient": 0.25},
  "rounding":  {"strength": 0.5},
  "occlusion": {"radius": 10, "strength": 0.5}
})";

const char* const minimal = R"({"frames": ["a.png"], "labels": []})";

// The message of the InvalidArgument that parsing `text` throws ("" and a failure if none).
std::string parse_error(const std::string& text)
{
    try {
        parse_scene(text, "base");
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InvalidArgument for " << text;
    return {};
}

void expect_rejected(const std::string& text, const std::string& expected)
{
    const std::string message = parse_error(text);
    EXPECT_NE(message.find(expected), std::string::npos) << "message: " << message << "\nexpected: " << expected;
}

// A minimal scene with `members` added at the top level (a JSON fragment starting with ',').
std::string with(const std::string& members)
{
    return R"({"frames": ["a.png"], "labels": [{"name": "ink", "color": "#000000"}])" + members + "}";
}

class SceneFiles : public ::testing::Test {
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::path(::testing::TempDir()) /
               ("celkit_scene_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    void put(const fs::path& path, const std::string& text)
    {
        fs::create_directories(path.parent_path());
        std::ofstream out(path, std::ios::binary);
        out << text;
        ASSERT_TRUE(out.good()) << path;
    }

    std::string load_error(const fs::path& file)
    {
        try {
            load_scene(file);
        } catch (const Error& e) {
            return e.what();
        }
        ADD_FAILURE() << "expected an error loading " << file;
        return {};
    }

    fs::path dir_;
};

}  // namespace

TEST(Scene, ParsesTheExample)
{
    const Scene s = parse_scene(example, "/scenes/a");
    EXPECT_EQ(s.base_dir, fs::path("/scenes/a"));
    ASSERT_EQ(s.frames.size(), 1u);
    EXPECT_EQ(s.frame_names[0], "lineart.png");
    EXPECT_EQ(s.frames[0], fs::path("/scenes/a/lineart.png"));

    ASSERT_EQ(s.labels.size(), 3u);
    EXPECT_EQ(s.labels[0].name, "paper");
    EXPECT_EQ(s.labels[0].kind, LabelKind::transparent);
    EXPECT_EQ(s.labels[1].name, "skin");
    EXPECT_EQ(s.labels[1].kind, LabelKind::color);
    EXPECT_FLOAT_EQ(s.labels[1].color[0], 0xf2 / 255.0f);
    EXPECT_FLOAT_EQ(s.labels[1].color[1], 0xc9 / 255.0f);
    EXPECT_FLOAT_EQ(s.labels[1].color[2], 0xa0 / 255.0f);
    EXPECT_EQ(s.labels[2].kind, LabelKind::texture);
    EXPECT_EQ(s.labels[2].texture_name, "textures/cloth.png");
    EXPECT_EQ(s.labels[2].texture, fs::path("/scenes/a/textures/cloth.png"));
    EXPECT_EQ(s.labels[2].scale, 1.0f);
    EXPECT_EQ(s.labels[2].rotation, 0.0f);
    EXPECT_EQ(s.labels[2].offset, (std::array<float, 2>{0.0f, 0.0f}));

    ASSERT_EQ(s.scribbles.size(), 1u);
    EXPECT_EQ(s.scribbles[0].label, 1);
    EXPECT_EQ(s.scribbles[0].points, (std::vector<ScenePoint>{{120, 80}, {140, 95}}));
    EXPECT_EQ(s.scribbles[0].width, 3.0f);
    EXPECT_FALSE(s.scribbles[0].hard);

    ASSERT_EQ(s.depth.size(), 2u);
    EXPECT_EQ(s.depth[0].kind, DepthKind::front_back);
    EXPECT_EQ(s.depth[0].front, (ScenePoint{130, 90}));
    EXPECT_EQ(s.depth[0].back, (ScenePoint{300, 40}));
    EXPECT_EQ(s.depth[1].kind, DepthKind::equal);
    EXPECT_EQ(s.depth[1].equal, (std::vector<ScenePoint>{{10, 10}, {20, 30}}));

    EXPECT_EQ(s.shading.light, (std::array<float, 3>{0.4f, 0.5f, 0.77f}));
    EXPECT_EQ(s.shading.ambient, 0.25f);
    EXPECT_EQ(s.rounding.strength, 0.5f);
    EXPECT_EQ(s.occlusion.radius, 10.0f);
    EXPECT_EQ(s.occlusion.strength, 0.5f);
    EXPECT_TRUE(s.pins.empty());
    EXPECT_EQ(s.fps, 12.0f);
}

TEST(Scene, AbsentSectionsTakeTheDefaults)
{
    const Scene s = parse_scene(minimal, "");
    EXPECT_EQ(s.frames[0], fs::path("a.png"));
    EXPECT_TRUE(s.labels.empty());
    EXPECT_TRUE(s.scribbles.empty());
    EXPECT_TRUE(s.depth.empty());
    EXPECT_TRUE(s.pins.empty());
    EXPECT_EQ(s.shading, Shading{});
    EXPECT_EQ(s.rounding, Rounding{});
    EXPECT_EQ(s.occlusion, Occlusion{});
    EXPECT_EQ(s.fps, 12.0f);

    const Scene t = parse_scene(
        R"({"frames": ["a.png"], "labels": [{"name": "t", "texture": "t.png"}],
            "scribbles": [{"label": "t", "points": [[1, 2]]}], "shading": {}, "rounding": {}, "occlusion": {}})",
        "");
    EXPECT_EQ(t.labels[0].scale, 1.0f);
    EXPECT_EQ(t.labels[0].rotation, 0.0f);
    EXPECT_EQ(t.scribbles[0].width, 3.0f);
    EXPECT_FALSE(t.scribbles[0].hard);
    EXPECT_EQ(t.shading, Shading{});
}

TEST(Scene, RoundTripsThroughTheWriter)
{
    const std::string text =
        R"({"frames": ["a.png", "b.png", "/abs/c.png"], "fps": 24.5,
            "labels": [{"name": "paper", "transparent": true}, {"name": "skin", "color": "#F2C9A0"},
                       {"name": "sky", "color": "#000000", "gradient": [{"point": [1, 2], "color": "#ff0000"}, {"point": [3.5, 4], "color": "#0000ff"}]},
                       {"name": "cloth", "texture": "t/cloth.png", "scale": 0.3, "rotation": -12.5, "offset": [1.25, -3]}],
            "scribbles": [{"label": "cloth", "points": [[0.1, 0.2]], "width": 1.5, "hard": true, "frame": 3},
                          {"label": "paper", "points": [[5, 6], [7, 8], [9, 10]]}],
            "depth": [{"equal": [[1, 2], [3, 4], [5, 6]]}, {"front": [0.7, 0.9], "back": [2, 3]}],
            "shading": {"light": [-0.1, 0.2, 0.3], "ambient": 1, "envmap": "env/matcap.png"},
            "rounding": {"strength": 0},
            "occlusion": {"radius": 0.2, "strength": 0},
            "pins": [{"frame": 3, "from": [1, 2], "to": [3.5, 4]}, {"frame": 2.0, "from": [0, 0], "to": [0, 0]}]})";
    for (const char* source : {example, minimal, text.c_str()}) {
        const Scene a = parse_scene(source, "/base");
        const std::string written = scene_to_json(a);
        const Scene b = parse_scene(written, "/base");
        EXPECT_EQ(a, b) << written;
        EXPECT_EQ(scene_to_json(b), written);  // canonical: a fixed point
    }
    const std::string written = scene_to_json(parse_scene(text, "/base"));
    EXPECT_NE(written.find("\"#f2c9a0\""), std::string::npos) << written;
    EXPECT_NE(written.find("0.3"), std::string::npos) << written;  // shortest float text, not 0.30000001...
    EXPECT_EQ(written.find("0.30000"), std::string::npos) << written;
    EXPECT_LT(written.find("\"frames\""), written.find("\"labels\"")) << written;  // documented key order
    const Scene env = parse_scene(text, "/base");
    EXPECT_EQ(env.shading.envmap_name, "env/matcap.png");
    EXPECT_EQ(env.shading.envmap, std::filesystem::path("/base/env/matcap.png"));
}

// A "save as" in another directory: relative frame, texture and envmap names re-expressed from there
// (absolute ones kept), so the saved scene names the same files; the rest unchanged.
TEST(Scene, RebasedSceneNamesTheSameFiles)
{
    const std::string text =
        R"({"frames": ["a.png", "/abs/c.png"], "labels": [{"name": "paper", "transparent": true},
            {"name": "cloth", "texture": "t/cloth.png"}], "shading": {"envmap": "env/m.png"},
            "scribbles": [{"label": "cloth", "points": [[1, 2]]}]})";
    const Scene a = parse_scene(text, "/base/scenes");
    const Scene b = rebase_scene(a, "/base/other/deeper");
    EXPECT_EQ(b.frame_names, (std::vector<std::string>{"../../scenes/a.png", "/abs/c.png"}));
    EXPECT_EQ(b.labels[1].texture_name, "../../scenes/t/cloth.png");
    EXPECT_EQ(b.shading.envmap_name, "../../scenes/env/m.png");
    const Scene c = parse_scene(scene_to_json(b), "/base/other/deeper");
    EXPECT_EQ(std::filesystem::path(c.frames[0]).lexically_normal(), std::filesystem::path("/base/scenes/a.png"));
    EXPECT_EQ(std::filesystem::path(c.labels[1].texture).lexically_normal(), std::filesystem::path("/base/scenes/t/cloth.png"));
    EXPECT_EQ(c.scribbles, a.scribbles);
    EXPECT_EQ(rebase_scene(a, "/base/scenes").frame_names, a.frame_names);  // the same directory: as written
}

TEST(Scene, WriterRejectsInconsistentScenes)
{
    Scene s = parse_scene(example, "");
    s.scribbles[0].label = 7;
    EXPECT_THROW(scene_to_json(s), InvalidArgument);
    s = parse_scene(example, "");
    s.frame_names.push_back("extra.png");
    EXPECT_THROW(scene_to_json(s), InvalidArgument);
}

TEST(Scene, RejectsMalformedScenes)
{
    // Structure and types.
    expect_rejected("[1, 2]", "top level: expected an object, got array");
    expect_rejected("42", "top level: expected an object, got number");
    expect_rejected(R"({"labels": []})", "top level: missing \"frames\"");
    expect_rejected(R"({"frames": ["a.png"]})", "top level: missing \"labels\"");
    expect_rejected(R"({"frames": [], "labels": []})", "frames: must not be empty");
    expect_rejected(R"({"frames": "a.png", "labels": []})", "frames: expected an array, got string");
    expect_rejected(R"({"frames": [3], "labels": []})", "frames[0]: expected a file path (string), got number");
    expect_rejected(R"({"frames": [""], "labels": []})", "frames[0]: expected a file path, got an empty string");
    expect_rejected(R"({"frames": ["a.png"], "labels": {}})", "labels: expected an array, got object");
    expect_rejected(with(R"(, "fram": 1)"), "fram: unknown key (known: frames, labels,");
    expect_rejected(with(R"(, "fps": 0)"), "fps: must be > 0");
    expect_rejected(with(R"(, "fps": "12")"), "fps: expected a number, got string");
    expect_rejected(with(R"(, "fps": 1e300)"), "fps: must be a finite number");
    expect_rejected(with(R"(, "fps": 1e999)"), "fps: must be a finite number");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": [[1, 2], [3, -1e999]]}])"),
                    "scribbles[0].points[1][1]: must be a finite number");

    // Labels.
    const std::string head = R"({"frames": ["a.png"], "labels": [{"name": "ok", "transparent": true}, )";
    expect_rejected(head + R"({"name": "x", "color": 3}]})",
                    R"(labels[1].color: expected a string like "#rrggbb", got number)");
    for (const char* bad : {"#12345", "#1234567", "123456#", "#12345g", "", "#"})
        expect_rejected(head + R"({"name": "x", "color": ")" + bad + R"("}]})",
                        "labels[1].color: expected a string like");
    expect_rejected(head + R"({"name": "ok", "color": "#000000"}]})", "labels[1].name: duplicate label name \"ok\"");
    expect_rejected(head + R"({"name": "", "color": "#000000"}]})", "labels[1].name: must not be empty");
    expect_rejected(head + R"({"color": "#000000"}]})", "labels[1]: missing \"name\"");
    expect_rejected(head + R"({"name": 5, "color": "#000000"}]})", "labels[1].name: expected a string, got number");
    expect_rejected(head + R"({"name": "x"}]})", "labels[1]: needs one of");
    expect_rejected(R"({"frames": ["a.png", "b.png"], "labels": [{"name": "t", "transparent": true}],
                        "scribbles": [{"label": "t", "points": [[1, 2]], "frame": 3}]})",
                    "scribbles[0].frame: must be in 1..2 (got 3)");
    expect_rejected(head + R"({"name": "x", "texture": "t.png", "gradient": []}]})",
                    "labels[1].gradient: only allowed with \"color\"");
    expect_rejected(head + R"({"name": "x", "color": "#000000", "gradient": []}]})", "labels[1].gradient: must not be empty");
    expect_rejected(head + R"({"name": "x", "color": "#000000", "gradient": [{"point": [1, 2]}]}]})",
                    "labels[1].gradient[0]: missing \"color\"");
    expect_rejected(head + R"({"name": "x", "color": "#000000", "gradient": [{"point": [1], "color": "#000000"}]}]})",
                    "labels[1].gradient[0].point");
    expect_rejected(head + R"({"name": "x", "transparent": false}]})", "labels[1]: needs one of");
    expect_rejected(head + R"({"name": "x", "transparent": 1}]})", "labels[1].transparent: expected true or false");
    expect_rejected(head + R"({"name": "x", "transparent": true, "color": "#000000"}]})",
                    "labels[1]: must have only one of");
    expect_rejected(head + R"({"name": "x", "color": "#000000", "texture": "t.png"}]})",
                    "labels[1]: must have only one of");
    expect_rejected(head + R"({"name": "x", "color": "#000000", "scale": 2}]})",
                    "labels[1].scale: only allowed with \"texture\"");
    expect_rejected(head + R"({"name": "x", "texture": "t.png", "scale": 0}]})", "labels[1].scale: must be in [0.0009765625, 1024] (got 0)");
    expect_rejected(head + R"({"name": "x", "texture": "t.png", "offset": [1]}]})",
                    "labels[1].offset: expected [x, y]");
    expect_rejected(head + R"({"name": "x", "texture": "t.png", "rotation": null}]})",
                    "labels[1].rotation: expected a number, got null");
    expect_rejected(
        head + R"({"name": "x", "textur": "t.png"}]})",
        "labels[1].textur: unknown key (known: name, transparent, color, gradient, texture, scale, rotation, offset)");

    // Scribbles.
    expect_rejected(
        with(R"(, "scribbles": [{"label": "ink", "points": [[1, 1]]}, {"label": "skn", "points": [[1, 1]]}])"),
        R"(scribbles[1].label: no label named "skn")");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": []}])"),
                    "scribbles[0].points: needs at least 1 point");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink"}])"), "scribbles[0]: missing \"points\"");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": [[1, 1], [2]]}])"),
                    "scribbles[0].points[1]: expected [x, y]");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": [[1, "y"]]}])"),
                    "scribbles[0].points[0][1]: expected a number, got string");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": [[1, 1e40]]}])"),
                    "scribbles[0].points[0][1]: must be a finite number");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": [[1, 1]], "width": -1}])"),
                    "scribbles[0].width: must be > 0");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": [[1, 1]], "hard": "no"}])"),
                    "scribbles[0].hard: expected true or false");
    expect_rejected(with(R"(, "scribbles": [{"label": "ink", "points": [[1, 1]], "wdith": 2}])"),
                    "scribbles[0].wdith: unknown key");

    // Depth.
    expect_rejected(with(R"(, "depth": [{}])"), "depth[0]: needs \"front\" and \"back\", or \"equal\"");
    expect_rejected(with(R"(, "depth": [{"front": [1, 1], "back": [2, 2], "equal": [[1, 1], [2, 2]]}])"),
                    "depth[0]: has both");
    expect_rejected(with(R"(, "depth": [{"front": [1, 1]}])"), "depth[0]: has \"front\" but no \"back\"");
    expect_rejected(with(R"(, "depth": [{"back": [1, 1]}])"), "depth[0]: has \"back\" but no \"front\"");
    expect_rejected(with(R"(, "depth": [{"equal": [[1, 1]]}])"), "depth[0].equal: needs at least 2 points, got 1");
    expect_rejected(with(R"(, "depth": [{"front": [1, 1], "back": {}}])"),
                    "depth[0].back: expected [x, y], got object");

    // Shading, rounding, occlusion.
    expect_rejected(with(R"(, "shading": {"light": [0, 0, 0]})"), "shading.light: must not be the zero vector");
    expect_rejected(with(R"(, "shading": {"light": [0, 1]})"), "shading.light: expected [x, y, z]");
    expect_rejected(with(R"(, "shading": {"ambient": 1.5})"), "shading.ambient: must be in [0, 1] (got 1.5)");
    expect_rejected(with(R"(, "shading": {"ambiant": 0.5})"), "shading.ambiant: unknown key (known: light, ambient, envmap)");
    expect_rejected(with(R"(, "shading": [])"), "shading: expected an object, got array");
    expect_rejected(with(R"(, "shading": {"envmap": 3})"), "shading.envmap: expected");
    expect_rejected(with(R"(, "rounding": {"strength": -0.1})"), "rounding.strength: must be in [0, 1000]");
    expect_rejected(with(R"(, "occlusion": {"radius": 0})"), "occlusion.radius: must be in [0.2, 200]");
    expect_rejected(with(R"(, "occlusion": {"strength": 2})"), "occlusion.strength: must be in [0, 1]");

    // Pins (one frame in these scenes: no frame number is valid).
    expect_rejected(with(R"(, "pins": [{"frame": 2, "from": [1, 1], "to": [1, 1]}])"),
                    "pins[0].frame: must be in 2..1");
    const std::string two = R"({"frames": ["a.png", "b.png"], "labels": [], "pins": [)";
    expect_rejected(two + R"({"frame": 1, "from": [1, 1], "to": [1, 1]}]})", "pins[0].frame: must be in 2..2");
    expect_rejected(two + R"({"frame": 2.5, "from": [1, 1], "to": [1, 1]}]})",
                    "pins[0].frame: expected an integer, got 2.5");
    expect_rejected(two + R"({"frame": 2, "to": [1, 1]}]})", "pins[0]: missing \"from\"");

    // Duplicate keys at any depth (JSON would silently keep the last one).
    expect_rejected(with(R"(, "frames": ["b.png"])"), "frames: duplicate key");
    expect_rejected(head + R"({"name": "x", "color": "#000000", "color": "#ffffff"}]})",
                    "labels[1].color: duplicate key");
    expect_rejected(
        with(R"(, "depth": [{"equal": [[1, 1], [2, 2]]}, {"front": [1, 1], "back": [2, 2], "back": [3, 3]}])"),
        "depth[1].back: duplicate key");

    // Syntax.
    expect_rejected(R"({"frames": ["a.png"], "labels": [})", "invalid JSON (byte ");
    expect_rejected("", "invalid JSON");
    expect_rejected(R"({"frames": ["a.png"], "labels": [], "x": "\u00ff)" + std::string("\xff\"}"), "invalid JSON");
}

TEST(Scene, DeepNestingAndHugeInputDoNotCrash)
{
    const std::string deep = with(R"(, "shading": )" + std::string(100000, '[') + std::string(100000, ']'));
    expect_rejected(deep, "shading: expected an object, got array");
    std::string many = R"({"frames": ["a.png"], "labels": [{"name": "i", "transparent": true}], "scribbles": [)";
    for (int i = 0; i < 20000; ++i) many += std::string(i ? "," : "") + R"({"label": "i", "points": [[1, 2]]})";
    EXPECT_EQ(parse_scene(many + "]}", "").scribbles.size(), 20000u);
}

TEST(Scene, ChecksPointsAgainstTheFrame)
{
    Scene s = parse_scene(example, "");
    EXPECT_NO_THROW(check_points_inside(s, 720, 576));
    const auto error_of = [&](int w, int h) -> std::string {
        try {
            check_points_inside(s, w, h);
        } catch (const InvalidArgument& e) {
            return e.what();
        }
        return {};
    };
    s.scribbles[0].points[1] = {900, 10};
    EXPECT_NE(error_of(720, 576).find("scribbles[0].points[1]: (900, 10) is outside frame 1 (720x576)"),
              std::string::npos)
        << error_of(720, 576);
    s.scribbles[0].points[1] = {719.5f, 575.5f};  // inside the last pixel
    EXPECT_NO_THROW(check_points_inside(s, 720, 576));
    s.scribbles[0].points[1] = {720, 10};  // the right edge is outside
    EXPECT_NE(error_of(720, 576).find("scribbles[0].points[1]: (720, 10)"), std::string::npos);
    s.scribbles[0].points = {{1, 1}};
    EXPECT_NE(error_of(200, 576).find("depth[0].back: (300, 40) is outside frame 1 (200x576)"), std::string::npos);
    s.depth[0] = {DepthKind::front_back, {1, 1}, {2, 2}, {}};
    EXPECT_NE(error_of(720, 20).find("depth[1].equal[1]: (20, 30)"), std::string::npos) << error_of(720, 20);
    s.depth.clear();
    s.pins.push_back({2, {1, 1}, {-0.5f, 3}});
    EXPECT_NE(error_of(720, 576).find("pins[0].to: (-0.5, 3)"), std::string::npos) << error_of(720, 576);
    EXPECT_THROW(check_points_inside(s, 0, 10), InvalidArgument);
    s.pins.clear();
    s.scribbles[0].width = 4.3e9f;
    EXPECT_NE(error_of(720, 576).find("px is wider than frame 1 (720x576, diagonal 923 px)"), std::string::npos)
        << error_of(720, 576);
    EXPECT_NE(error_of(720, 576).find("scribbles[0].width: 4"), std::string::npos) << error_of(720, 576);
    s.scribbles[0].width = 900.0f;  // wide, but within the diagonal
    EXPECT_NO_THROW(check_points_inside(s, 720, 576));
}

TEST(Scene, FuzzedInputOnlyThrowsCelkitErrors)
{
    std::mt19937 engine(20240611u);
    const std::string original = example;
    int parsed = 0;
    for (int round = 0; round < 2000; ++round) {
        std::string text = original;
        const int edits = 1 + static_cast<int>(engine() % 4);
        for (int e = 0; e < edits && !text.empty(); ++e) {
            const std::size_t at = engine() % text.size();
            switch (engine() % 4) {
                case 0:
                    text[at] = static_cast<char>(engine());
                    break;
                case 1:
                    text.erase(at, 1 + engine() % 8);
                    break;
                case 2:
                    text.insert(at, 1, "[]{},:\"0-e.#"[engine() % 12]);
                    break;
                default:
                    text.resize(at);
                    break;
            }
        }
        try {
            parse_scene(text, "base");
            ++parsed;
        } catch (const Error&) {
        } catch (const std::exception& e) {
            ADD_FAILURE() << "non-celkit exception " << e.what() << " for:\n" << text;
        }
    }
    EXPECT_GT(parsed, 0);  // some mutations (inside strings, digits) still give valid scenes
}

TEST_F(SceneFiles, LoadsAndSaves)
{
    put(dir_ / "lineart.png", "x");
    put(dir_ / "textures" / "cloth.png", "x");
    const fs::path file = dir_ / "scene.json";
    put(file, example);
    const Scene s = load_scene(file);
    EXPECT_EQ(s.base_dir, dir_);
    EXPECT_EQ(s.frames[0], dir_ / "lineart.png");
    EXPECT_EQ(s.labels[2].texture, dir_ / "textures" / "cloth.png");

    const fs::path copy = dir_ / "copy.json";
    save_scene(s, copy);
    EXPECT_EQ(load_scene(copy), s);
}

TEST_F(SceneFiles, LoadReportsFileProblems)
{
    std::string message = load_error(dir_ / "absent.json");
    EXPECT_NE(message.find("absent.json: no such file"), std::string::npos) << message;

    put(dir_ / "textures" / "cloth.png", "x");
    put(dir_ / "scene.json", example);
    message = load_error(dir_ / "scene.json");
    EXPECT_NE(message.find("scene.json: frames[0]: file \"lineart.png\" not found (relative to " + dir_.string() + ")"),
              std::string::npos)
        << message;

    put(dir_ / "lineart.png", "x");
    fs::remove(dir_ / "textures" / "cloth.png");
    message = load_error(dir_ / "scene.json");
    EXPECT_NE(message.find("scene.json: labels[2].texture: file \"textures/cloth.png\" not found"), std::string::npos)
        << message;

    put(dir_ / "broken.json", "{\n  \"frames\": [\"lineart.png\"],\n  \"labels\": [\n}\n");
    message = load_error(dir_ / "broken.json");
    EXPECT_NE(message.find("broken.json: invalid JSON (byte "), std::string::npos) << message;
    EXPECT_NE(message.find("line 4"), std::string::npos) << message;

    put(dir_ / "typo.json", R"({"frames": ["lineart.png"], "labels": [], "scribles": []})");
    try {
        load_scene(dir_ / "typo.json");
        ADD_FAILURE() << "expected an InvalidArgument";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("typo.json: scribles: unknown key"), std::string::npos) << e.what();
    }
}
