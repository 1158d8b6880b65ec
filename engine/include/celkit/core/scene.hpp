// Scene files (JSON): the frames to colour, the labels (transparent, flat colour or texture), the
// scribbles that place them, depth constraints, shading, rounding, occlusion, pins and the frame rate.
// Parsing validates everything that can be checked without reading images; every error names the JSON
// path and the problem, e.g. `scribbles[3].label: no label named "skn"`. Unknown and duplicate keys are
// errors. The format is described for users in the README ("Scene files").
//
// Coordinates are pixels of frame 1: origin at the top-left corner, x to the right, y down; the point
// (x, y) lies in pixel (floor(x), floor(y)). Frames are numbered from 1 as in the file format.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace celkit {

struct ScenePoint {
    float x = 0.0f;
    float y = 0.0f;
    bool operator==(const ScenePoint&) const = default;
};

enum class LabelKind { transparent, color, texture };

// A control point of a colour gradient (TexToons section 3.3): the colour at a point of frame 1.
struct GradientStop {
    ScenePoint point;
    std::array<float, 3> color{0.0f, 0.0f, 0.0f};  // RGB in [0,1], written as "#rrggbb"
    bool operator==(const GradientStop&) const = default;
};

// A label's index in Scene::labels is its value in the label pass.
struct Label {
    std::string name;  // non-empty, unique within the scene
    LabelKind kind = LabelKind::transparent;
    // kind == color: RGB in [0,1] as written ("#rrggbb" / 255); written back as "#rrggbb",
    // so values that are not multiples of 1/255 are rounded on save.
    std::array<float, 3> color{0.0f, 0.0f, 0.0f};
    // kind == color, optional: a smooth gradient through these colours (harmonic interpolation inside
    // each region of the label that holds a stop; regions without one keep `color`).
    std::vector<GradientStop> gradient;
    // kind == texture: the file as written in the scene (relative to the scene file unless absolute)
    // and resolved against Scene::base_dir.
    std::string texture_name;
    std::filesystem::path texture;
    float scale = 1.0f;                       // in [1 / kMaxTextureScale, kMaxTextureScale]; default 1
    float rotation = 0.0f;                    // degrees, any finite value; default 0
    std::array<float, 2> offset{0.0f, 0.0f};  // [x, y] in pixels; default [0, 0]
    bool operator==(const Label&) const = default;
};

struct Scribble {
    int label = 0;                   // index into Scene::labels (the file names the label)
    std::vector<ScenePoint> points;  // at least one
    float width = 3.0f;              // > 0, pixels; default 3
    bool hard = false;               // default false
    // The frame it is drawn on (1 .. number of frames; default 1): a correction scribble of a later
    // frame, in that frame's coordinates, carried forward from there.
    int frame = 1;
    bool operator==(const Scribble&) const = default;
};

enum class DepthKind { front_back, equal };

// Either "front" is in front of "back", or all "equal" points lie at the same depth (at least two).
struct DepthConstraint {
    DepthKind kind = DepthKind::front_back;
    ScenePoint front;
    ScenePoint back;
    std::vector<ScenePoint> equal;
    bool operator==(const DepthConstraint&) const = default;
};

struct Shading {
    // Direction towards the light (x right, y down, z towards the viewer), kept as written; any non-zero
    // length. Default [0.4, 0.5, 0.77].
    std::array<float, 3> light{0.4f, 0.5f, 0.77f};
    float ambient = 0.25f;  // in [0,1]; default 0.25
    // Optional environment/matcap image indexed by the normal (Lumo), as written and resolved against
    // Scene::base_dir; empty: Lambert shading from `light`.
    std::string envmap_name;
    std::filesystem::path envmap;
    bool operator==(const Shading&) const = default;
};

// A texture's placement: a scale beyond 1024 either way maps a frame to one texel or a texel to more than a
// frame; offsets within 2^16 px keep texture coordinates to 1/128 px in fp32 (bilinear weights need that).
inline constexpr float kMaxTextureScale = 1024.0f, kMaxTextureOffset = 65536.0f;
inline constexpr float kMaxRoundingStrength = 1000.0f;
struct Rounding {
    float strength = 0.5f;  // in [0, kMaxRoundingStrength]; default 0.5
    bool operator==(const Rounding&) const = default;
};

// The occlusion blurs depth with sigma = radius / 2: the filters' sigma range (ops/filter_kernels.hpp).
inline constexpr float kMinOcclusionRadius = 0.2f, kMaxOcclusionRadius = 200.0f;
struct Occlusion {
    float radius = 10.0f;   // in [kMinOcclusionRadius, kMaxOcclusionRadius], pixels; default 10
    float strength = 0.5f;  // in [0,1]; default 0.5
    bool operator==(const Occlusion&) const = default;
};

// Moves the point `from` (frame 1) to `to` in frame `frame`.
struct Pin {
    int frame = 2;  // 2 .. number of frames
    ScenePoint from;
    ScenePoint to;
    bool operator==(const Pin&) const = default;
};

// Absent optional sections take the defaults above; absent arrays are empty. "frames" and "labels" are
// required (frames non-empty).
struct Scene {
    std::filesystem::path base_dir;             // the scene file's directory; relative paths resolve against it
    std::vector<std::string> frame_names;       // as written in the file (what save_scene writes)
    std::vector<std::filesystem::path> frames;  // frame_names resolved against base_dir
    std::vector<Label> labels;
    std::vector<Scribble> scribbles;     // may be empty
    std::vector<DepthConstraint> depth;  // default empty
    Shading shading;
    Rounding rounding;
    Occlusion occlusion;
    std::vector<Pin> pins;  // default empty
    float fps = 12.0f;      // > 0; default 12
    bool operator==(const Scene&) const = default;
};

// Parses and validates scene JSON; relative paths resolve against base_dir. Throws InvalidArgument
// "<json path>: <problem>" (or "invalid JSON: <parser message with line, column and byte>"). Does not
// touch the file system.
Scene parse_scene(std::string_view json_text, const std::filesystem::path& base_dir);

// Reads and parses `file` (base_dir = its directory) and checks that every frame and texture file
// exists. IoError naming the file if it cannot be read; content errors are InvalidArgument prefixed with
// "<file>: "; a missing frame or texture file is an IoError like
// `scene.json: frames[0]: file "x.png" not found (relative to DIR)`.
Scene load_scene(const std::filesystem::path& file);

// Canonical pretty JSON (4-space indent, a value on one line where it fits in 120 columns and arrays of
// numbers always, keys in the documented order,
// every field written including defaults, whole numbers without ".0", other numbers as the shortest text
// that reads back as the same float, paths as written). InvalidArgument if the scene is inconsistent (e.g. a scribble's
// label index out of range, frame_names and frames of different lengths).
std::string scene_to_json(const Scene& scene);

// scene_to_json written through io::write_file_atomic.
void save_scene(const Scene& scene, const std::filesystem::path& file);

// The scene as a file in `dir` would name its files: every relative frame, texture and envmap path
// re-expressed relative to `dir` (absolute ones stay), base_dir = dir. For a "save as" elsewhere.
Scene rebase_scene(const Scene& scene, const std::filesystem::path& dir);

// Checks that every scribble, depth and pin point lies inside frame 1 (0 <= x < width, 0 <= y < height);
// InvalidArgument like `scribbles[0].points[1]: (900, 10) is outside frame 1 (720x576)`.
void check_points_inside(const Scene& scene, int width, int height);

}  // namespace celkit
