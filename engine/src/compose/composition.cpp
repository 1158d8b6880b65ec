// Composition files and rendering (compose/composition.hpp).
#include "celkit/compose/composition.hpp"

#include "celkit/compose/composer.hpp"

#include <cmath>
#include <numbers>

#include "celkit/core/error.hpp"
#include "celkit/core/pixel_budget.hpp"
#include "core/json_read.hpp"
#include "compose/placement.hpp"
#include "segment/selection_json.hpp"

namespace celkit::compose {

using namespace json_read;

namespace {

Strip strip_at(const json& j, const std::string& path)
{
    Strip s = pairs_at(j, path, 2);
    try {
        check_strip(s, "scribble");
    } catch (const InvalidArgument&) {
        fail(path, "has zero length");
    }
    return s;
}

// A rigid scale beyond this factor either way shrinks any fragment to nothing or grows it past any canvas.
constexpr float kMaxScale = 64.0f;

FragmentSpec parse_fragment(const json& j, const std::string& path, const std::filesystem::path& base_dir, int width,
                            int height)
{
    object_at(j, path, {"source", "select", "mode", "scribbles", "transform"});
    FragmentSpec f;
    if (!j.contains("source")) fail(key_path(path, "source"), "missing (the cartoon to take the fragment from)");
    f.source_name = file_at(j["source"], key_path(path, "source"));
    const std::filesystem::path written(f.source_name);
    f.source = written.is_absolute() ? written : base_dir / written;
    if (!j.contains("select")) fail(key_path(path, "select"), "missing (points, scribbles or a curve)");
    f.select = segment::selection_from_json(j["select"], key_path(path, "select"));
    if (j.contains("mode")) {
        const std::string& mode = string_at(j["mode"], key_path(path, "mode"));
        if (mode == "uniform")
            f.mode = Mode::uniform;
        else if (mode == "warp")
            f.mode = Mode::warp;
        else if (mode == "rigid")
            f.mode = Mode::rigid;
        else
            fail(key_path(path, "mode"), "expected \"uniform\", \"warp\" or \"rigid\", got " + quote_text(mode));
    }
    const std::string spath = key_path(path, "scribbles"), tpath = key_path(path, "transform");
    if (f.mode == Mode::rigid) {
        if (j.contains("scribbles")) fail(spath, "only for modes \"uniform\" and \"warp\" (this fragment is rigid)");
        if (j.contains("transform")) {
            const json& t = object_at(j["transform"], tpath, {"translate", "rotate", "scale", "flip", "mirror"});
            if (t.contains("translate")) f.transform.translate = pair_at(t["translate"], key_path(tpath, "translate"));
            if (t.contains("rotate")) f.transform.rotate = number_at(t["rotate"], key_path(tpath, "rotate"));
            if (t.contains("scale"))
                f.transform.scale = range_at(t["scale"], key_path(tpath, "scale"), 1.0f / kMaxScale, kMaxScale);
            if (t.contains("flip")) f.transform.flip = bool_at(t["flip"], key_path(tpath, "flip"));
            if (t.contains("mirror")) f.transform.mirror = bool_at(t["mirror"], key_path(tpath, "mirror"));
        }
        return f;
    }
    if (j.contains("transform")) fail(tpath, "only for mode \"rigid\"");
    if (!j.contains("scribbles")) fail(spath, "missing (mode \"uniform\" and \"warp\" need a source and a target scribble)");
    const json& s = object_at(j["scribbles"], spath, {"source", "target"});
    if (!s.contains("source")) fail(key_path(spath, "source"), "missing");
    if (!s.contains("target")) fail(key_path(spath, "target"), "missing");
    f.scribble_source = strip_at(s["source"], key_path(spath, "source"));
    f.scribble_target = strip_at(s["target"], key_path(spath, "target"));
    check_near(f.scribble_target, key_path(spath, "target"), width, height, "canvas");
    return f;
}

}  // namespace

Composition parse_composition(std::string_view json_text, const std::filesystem::path& base_dir)
{
    const json root = parse_text(json_text);
    object_at(root, "", {"canvas", "fragments"});
    Composition c;
    if (!root.contains("canvas")) fail("canvas", "missing (its size)");
    const json& canvas = object_at(root["canvas"], "canvas", {"size", "background"});
    if (!canvas.contains("size")) fail("canvas.size", "missing ([width, height] in pixels)");
    const json& size = canvas["size"];
    if (!size.is_array() || size.size() != 2) fail("canvas.size", "expected [width, height]");
    c.width = integer_at(size[0], "canvas.size[0]");
    c.height = integer_at(size[1], "canvas.size[1]");
    if (c.width < 1 || c.height < 1 || c.width > 16384 || c.height > 16384)
        fail("canvas.size", "must be 1-16384 pixels each (got " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                                ")");
    check_pixel_budget("canvas.size", c.width, c.height);  // before any canvas is allocated
    if (canvas.contains("background")) c.background = color_at(canvas["background"], "canvas.background");
    if (!root.contains("fragments")) fail("fragments", "missing");
    const json& fragments = array_at(root["fragments"], "fragments", false);
    for (std::size_t i = 0; i < fragments.size(); ++i)
        c.fragments.push_back(parse_fragment(fragments[i], index_path("fragments", i), base_dir, c.width, c.height));
    return c;
}

Composition load_composition(const std::filesystem::path& file)
{
    const std::string text = read_text_file(file, "composition file");
    const std::filesystem::path base_dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    Composition c;
    try {
        c = parse_composition(text, base_dir);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(file.string() + ": " + e.what());
    }
    for (std::size_t i = 0; i < c.fragments.size(); ++i) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(c.fragments[i].source, ec))
            throw IoError(file.string() + ": " + key_path(index_path("fragments", i), "source") + ": file " +
                          quote_text(c.fragments[i].source_name) + " not found (relative to " + base_dir.string() + ")");
    }
    return c;
}

ops::InverseWarp fragment_warp(const FragmentSpec& f, const std::array<float, 4>& bounds, const ComposeParams& params)
{
    ops::InverseWarp w;
    if (f.mode == Mode::rigid) {
        // source = M (X - c - t) + c with M = F S^-1 R^T (F the flip/mirror signs, R clockwise on screen).
        const RigidTransform& t = f.transform;
        const double a = t.rotate * std::numbers::pi / 180.0;
        const double cs = std::cos(a) / t.scale, sn = std::sin(a) / t.scale;
        const double fx = t.mirror ? -1.0 : 1.0, fy = t.flip ? -1.0 : 1.0;
        const double m00 = fx * cs, m01 = fx * sn, m10 = -fy * sn, m11 = fy * cs;
        const double cx = 0.5 * (bounds[0] + bounds[2]), cy = 0.5 * (bounds[1] + bounds[3]);
        const double ox = cx + t.translate[0], oy = cy + t.translate[1];
        w.affine = {static_cast<float>(m00), static_cast<float>(m01), static_cast<float>(cx - m00 * ox - m01 * oy),
                    static_cast<float>(m10), static_cast<float>(m11), static_cast<float>(cy - m10 * ox - m11 * oy)};
        return w;
    }
    w.lines = true;
    w.pairs = correspond(f.scribble_source, f.scribble_target, params.correspond);
    if (f.mode == Mode::uniform) w.perpendicular_scale = strip_length(f.scribble_source) / strip_length(f.scribble_target);
    return w;
}

ComposeResult render_composition(const Composition& c, const segment::SegmentParams& segment_params,
                                 const ComposeParams& params, const ops::Exec& exec, const segment::Progress& progress)
{
    Composer composer(segment_params, params, exec);
    return composer.render(c, params.svg, progress);
}

}  // namespace celkit::compose
