// Composition files and rendering (compose/composition.hpp).
#include "celkit/compose/composition.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <optional>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/pixel_budget.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/segment/cache.hpp"
#include "celkit/segment/cut.hpp"
#include "celkit/segment/extract.hpp"
#include "celkit/vector/svg.hpp"
#include "celkit/vector/vectorize.hpp"
#include "core/json_read.hpp"
#include "segment/selection_json.hpp"

namespace celkit::compose {

using namespace json_read;

namespace {

// Placement coordinates must lie within kNear sizes of the image they refer to (the canvas for targets,
// the source for source scribbles, the canvas for a rigid fragment's new centre): farther off they are a
// typo or a fuzzed value, and floats that far out lose the precision the warp needs.
constexpr double kNear = 4.0;

bool near_image(double x, double y, int w, int h)
{
    return x >= -kNear * w && x <= (kNear + 1.0) * w && y >= -kNear * h && y <= (kNear + 1.0) * h;
}

void check_near(const Strip& pts, const std::string& path, int w, int h, const char* image)
{
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (!near_image(pts[i][0], pts[i][1], w, h)) {
            // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + std::string&&.
            std::string problem = "(";
            problem += float_text(pts[i][0]);
            problem += ", ";
            problem += float_text(pts[i][1]);
            problem += ") lies more than " + std::to_string(int(kNear)) + " image sizes outside the " + image + " (" +
                       std::to_string(w) + "x" + std::to_string(h) + ")";
            fail(index_path(path, i), problem);
        }
}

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

namespace {

struct Source {
    ImageF image;
    segment::Segmentation seg;
    std::array<float, 3> outline_colour{};  // with ComposeParams::svg: once per source, not per fragment
};

// A fragment's curves on the canvas: every control point through the forward map; pieces are halved
// first under a non-affine warp so the cubic follows the bend.
void warp_vectors(vector::VectorImage& v, const ops::InverseWarp& warp, const ops::MorphParams& params, int width,
                  int height)
{
    auto map = [&](vector::Point p) {
        const ops::Point2 q = ops::forward_map(warp, params, {static_cast<float>(p.x), static_cast<float>(p.y)});
        return vector::Point{q[0], q[1]};
    };
    for (vector::Chain& chain : v.chains) {
        std::vector<vector::Bezier> pieces;
        for (const vector::Bezier& b : chain.pieces) {
            if (!warp.lines) {
                pieces.push_back({map(b.p0), map(b.p1), map(b.p2), map(b.p3), b.line});
                continue;
            }
            // de Casteljau at t = 1/2.
            const vector::Point a = 0.5 * (b.p0 + b.p1), m = 0.5 * (b.p1 + b.p2), c = 0.5 * (b.p2 + b.p3);
            const vector::Point ab = 0.5 * (a + m), bc = 0.5 * (m + c), mid = 0.5 * (ab + bc);
            pieces.push_back({map(b.p0), map(a), map(ab), map(mid), false});
            pieces.push_back({map(mid), map(bc), map(c), map(b.p3), false});
        }
        chain.pieces = std::move(pieces);
    }
    v.width = width, v.height = height;
}

}  // namespace

ComposeResult render_composition(const Composition& c, const segment::SegmentParams& segment_params,
                                 const ComposeParams& params, const ops::Exec& exec, const segment::Progress& progress)
{
    const auto starting = [&](const std::string& stage) {
        if (progress) progress(stage);
    };
    if (c.width < 1 || c.height < 1) throw InvalidArgument("composition: empty canvas");
    check_pixel_budget("canvas.size", c.width, c.height);
    ComposeResult result;
    std::vector<std::unique_ptr<Source>> sources;
    std::map<std::filesystem::path, std::size_t> source_of;
    // Fragments over a transparent canvas, which goes over the background at the end ("over" is
    // associative): the same picture, and the fragments' coverage as alpha.
    ImageF canvas(c.width, c.height, 4);
    std::vector<vector::VectorImage> vectors;
    std::unique_ptr<gpu::Recorder> rec;
    std::unique_ptr<gpu::GpuImage> gpu_canvas;
    if (exec.backend == ops::Backend::gpu) {
        rec = std::make_unique<gpu::Recorder>(*exec.context);
        gpu_canvas = std::make_unique<gpu::GpuImage>(*exec.context, c.width, c.height, 4);
        gpu::upload(*rec, *gpu_canvas, canvas);
    }
    for (std::size_t i = 0; i < c.fragments.size(); ++i) {
        const FragmentSpec& spec = c.fragments[i];
        const std::string path = index_path("fragments", i);
        auto [it, added] = source_of.try_emplace(spec.source, sources.size());
        if (added) {
            auto s = std::make_unique<Source>();
            s->image = io::read_image(spec.source).pixels;
            sources.push_back(std::move(s));
            result.sources.push_back(spec.source);
        }
        Source& src = *sources[it->second];
        if (spec.mode != Mode::rigid)  // before the source's segmentation, the slow part
            check_near(spec.scribble_source, key_path(key_path(path, "scribbles"), "source"), src.image.width(),
                       src.image.height(), "source image");
        if (added) {
            try {
                const std::string name = spec.source.filename().string();
                const segment::Progress stages = [&](std::string_view stage) { starting(name + ": " + std::string(stage)); };
                if (params.segment_cache.empty()) {
                    src.seg = segment::segment(src.image, segment_params, exec, stages);
                } else {
                    bool hit = false;
                    src.seg = segment::cached_segment(params.segment_cache, spec.source, src.image, segment_params, exec,
                                                      stages, &hit,
                                                      [&](const std::string& w) { result.warnings.push_back(w); });
                    result.sources_cached += hit;
                }
            } catch (const InvalidArgument& e) {
                throw InvalidArgument(spec.source.string() + ": " + e.what());
            }
            if (params.svg) src.outline_colour = vector::outline_colour(src.seg, src.image);
        }
        // The selection's cuts split regions of this fragment's copy of the segmentation only.
        std::optional<segment::Segmentation> cut;
        if (!spec.select.cuts.empty()) cut = segment::apply_cuts(src.seg, spec.select.cuts);
        const segment::Segmentation& seg = cut ? *cut : src.seg;
        PlacedFragment placed;
        placed.source_index = it->second;
        try {
            placed.regions = segment::select_regions(seg, spec.select);
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(key_path(path, "select") + ": " + e.what());
        }
        starting(path + ": extracting");
        const segment::Fragment f = segment::extract_fragment(seg, placed.regions, exec);
        const int ss = seg.supersample;
        int bx0 = src.image.width(), by0 = src.image.height(), bx1 = 0, by1 = 0;
        for (int y = 0; y < f.dense_mask.height(); ++y)
            for (int x = 0; x < f.dense_mask.width(); ++x)
                if (f.dense_mask.at(x, y)) {
                    bx0 = std::min(bx0, x / ss), by0 = std::min(by0, y / ss);
                    bx1 = std::max(bx1, x / ss + 1), by1 = std::max(by1, y / ss + 1);
                }
        placed.bounds = {float(bx0), float(by0), float(bx1), float(by1)};
        if (spec.mode == Mode::rigid &&
            !near_image(0.5 * (bx0 + bx1) + double(spec.transform.translate[0]),
                        0.5 * (by0 + by1) + double(spec.transform.translate[1]), c.width, c.height))
            fail(key_path(key_path(path, "transform"), "translate"),
                 "moves the fragment's centre more than " + std::to_string(int(kNear)) + " canvas sizes outside the canvas (" +
                     std::to_string(c.width) + "x" + std::to_string(c.height) + ")");
        // The warp and its use: internal refusals (a singular map from a degenerate transform or
        // scribble) name the fragment.
        starting(path + ": warping");
        try {
            placed.warp = fragment_warp(spec, placed.bounds, params);
            // The crop's origin: source coordinates relative to it.
            ops::InverseWarp local = placed.warp;
            if (local.lines) {
                for (ops::FeatureLinePair& l : local.pairs) {
                    l.source_p[0] -= placed.bounds[0], l.source_p[1] -= placed.bounds[1];
                    l.source_q[0] -= placed.bounds[0], l.source_q[1] -= placed.bounds[1];
                }
            } else {
                local.affine[2] -= placed.bounds[0], local.affine[5] -= placed.bounds[1];
            }
            const auto& b = placed.bounds;
            const ImageF crop = segment::dense_fragment_crop(src.image, seg, f, static_cast<int>(b[0]), static_cast<int>(b[1]),
                                                             static_cast<int>(b[2]), static_cast<int>(b[3]));
            if (rec) {
                auto& image = rec->transient<gpu::GpuImage>(*exec.context, crop.width(), crop.height(), 4);
                gpu::upload(*rec, image, crop);
                ops::morph_over_gpu(*rec, image, static_cast<float>(ss), local, params.morph, *gpu_canvas);
            } else {
                ops::morph_over_cpu(crop, static_cast<float>(ss), local, params.morph, canvas);
            }
            if (params.svg) {
                vector::VectorParams vp;
                vp.fit = params.fit;
                vp.regions = placed.regions;
                vp.fragment_mask = &f.dense_mask;
                vp.outline_colour = src.outline_colour;
                vectors.push_back(vector::vectorize(seg, vp));
                warp_vectors(vectors.back(), placed.warp, params.morph, c.width, c.height);
            }
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(path + ": " + e.what());
        }
        result.fragments.push_back(std::move(placed));
    }
    if (params.svg) result.svg = vector::to_svg(vectors, c.width, c.height, c.background);
    if (rec) {
        gpu::download(*rec, *gpu_canvas, canvas);
        const auto times = rec->submit();
        if (exec.pass_times) exec.pass_times->insert(exec.pass_times->end(), times.begin(), times.end());
    }
    result.image = ImageF(c.width, c.height, 3);
    result.alpha = ImageF(c.width, c.height, 1);
    for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width; ++x) {
            const float a = canvas.at(x, y, 3);
            for (int k = 0; k < 3; ++k)
                result.image.at(x, y, k) =
                    std::clamp(canvas.at(x, y, k) + (1.0f - a) * c.background[static_cast<std::size_t>(k)], 0.0f, 1.0f);
            result.alpha.at(x, y) = std::clamp(a, 0.0f, 1.0f);
        }
    return result;
}

}  // namespace celkit::compose
