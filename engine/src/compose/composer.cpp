// Sources and fragments held between renders (compose/composer.hpp).
#include "celkit/compose/composer.hpp"

#include <algorithm>
#include <set>

#include "celkit/compose/composition.hpp"

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/pixel_budget.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/segment/cache.hpp"
#include "celkit/segment/cut.hpp"
#include "celkit/vector/svg.hpp"
#include "celkit/vector/vectorize.hpp"
#include "compose/placement.hpp"
#include "core/json_read.hpp"
#include "segment/selection_json.hpp"

namespace celkit::compose {

using json_read::fail;
using json_read::index_path;
using json_read::key_path;

namespace {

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

std::string extraction_key(const FragmentSpec& spec)
{
    return spec.source.string() + '\n' + segment::selection_to_json(spec.select).dump();
}

// What a fragment draws on a canvas of a given size: its extraction and its placement.
std::string fragment_key(const FragmentSpec& f, int width, int height)
{
    Composition one;
    one.width = width, one.height = height;
    one.fragments = {f};
    one.fragments[0].source_name = f.source.string();
    return composition_to_json(one);
}

}  // namespace

Composer::Composer(const segment::SegmentParams& segment_params, const ComposeParams& params, const ops::Exec& exec)
    : segment_params_(segment_params), params_(params), exec_(exec)
{
}

std::shared_ptr<const Composer::Source> Composer::source(const std::filesystem::path& file,
                                                          const segment::Progress& progress)
{
    if (const auto it = sources_.find(file); it != sources_.end()) return it->second;
    return segment_source(file, io::read_image(file).pixels, progress);
}

std::shared_ptr<const Composer::Source> Composer::segment_source(const std::filesystem::path& file, ImageF image,
                                                                  const segment::Progress& progress)
{
    auto s = std::make_shared<Source>();
    s->path = file;
    s->image = std::move(image);
    try {
        const std::string name = file.filename().string();
        const segment::Progress stages = [&](std::string_view stage) {
            if (progress) progress(name + ": " + std::string(stage));
        };
        if (params_.segment_cache.empty()) {
            s->seg = segment::segment(s->image, segment_params_, exec_, stages);
        } else {
            s->seg = segment::cached_segment(params_.segment_cache, file, s->image, segment_params_, exec_, stages,
                                             &s->from_cache, [&](const std::string& w) { warnings_.push_back(w); });
        }
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(file.string() + ": " + e.what());
    }
    sources_[file] = s;
    return s;
}

std::shared_ptr<const Composer::Extracted> Composer::extract(const FragmentSpec& spec, const segment::Progress& progress)
{
    return extract_at(spec, "", progress);
}

std::shared_ptr<const Composer::Extracted> Composer::extract_at(const FragmentSpec& spec, const std::string& path,
                                                                 const segment::Progress& progress)
{
    const std::string key = extraction_key(spec);
    if (const auto it = extracted_.find(key); it != extracted_.end()) return it->second;
    auto e = std::make_shared<Extracted>();
    e->source = source(spec.source, progress);
    // The selection's cuts split regions of this fragment's copy of the segmentation only.
    if (!spec.select.cuts.empty()) e->cut = segment::apply_cuts(e->source->seg, spec.select.cuts);
    const segment::Segmentation& seg = e->segmentation();
    try {
        e->regions = segment::select_regions(seg, spec.select);
    } catch (const InvalidArgument& err) {
        throw InvalidArgument(key_path(path, "select") + ": " + err.what());
    }
    if (progress) progress((path.empty() ? std::string("fragment") : path) + ": extracting");
    e->fragment = segment::extract_fragment(seg, e->regions, exec_);
    const segment::Fragment& f = e->fragment;
    const ImageF& image = e->source->image;
    const int ss = seg.supersample;
    int bx0 = image.width(), by0 = image.height(), bx1 = 0, by1 = 0;
    for (int y = 0; y < f.dense_mask.height(); ++y)
        for (int x = 0; x < f.dense_mask.width(); ++x)
            if (f.dense_mask.at(x, y)) {
                bx0 = std::min(bx0, x / ss), by0 = std::min(by0, y / ss);
                bx1 = std::max(bx1, x / ss + 1), by1 = std::max(by1, y / ss + 1);
            }
    e->bounds = {float(bx0), float(by0), float(bx1), float(by1)};
    extracted_[key] = e;
    return e;
}

ComposeResult Composer::render(const Composition& c, bool svg, const segment::Progress& progress)
{
    const auto starting = [&](const std::string& stage) {
        if (progress) progress(stage);
    };
    if (c.width < 1 || c.height < 1) throw InvalidArgument("composition: empty canvas");
    check_pixel_budget("canvas.size", c.width, c.height);
    const std::size_t warned = warnings_.size();
    ComposeResult result;
    std::set<std::filesystem::path> counted;
    std::set<std::string> used;
    // The bottom fragments the last render drew the same: their canvas is kept.
    std::vector<std::string> keys;
    for (const FragmentSpec& f : c.fragments) keys.push_back(fragment_key(f, c.width, c.height));
    // What this render holds on the device becomes valid only with its submit: until then a failure
    // (a bad fragment further up) forgets it.
    struct Pending {
        std::vector<const Extracted*> uploads;
        std::vector<std::string>* under_keys = nullptr;
        bool done = false;
        ~Pending()
        {
            if (done) return;
            for (const Extracted* e : uploads) e->gpu_crop.reset();
            if (under_keys) under_keys->clear();
        }
    } pending;
    std::vector<std::string> new_under_keys;
    std::size_t reuse = 0;
    if (!under_keys_.empty() && under_keys_.size() < keys.size() && std::equal(under_keys_.begin(), under_keys_.end(), keys.begin()))
        reuse = under_keys_.size();
    ImageF canvas(c.width, c.height, 4);
    std::vector<vector::VectorImage> vectors;
    std::map<const Source*, std::array<float, 3>> outline_colours;  // with svg: once per source
    std::unique_ptr<gpu::Recorder> rec;
    std::unique_ptr<gpu::GpuImage> gpu_canvas;
    if (exec_.backend == ops::Backend::gpu) {
        rec = std::make_unique<gpu::Recorder>(*exec_.context);
        gpu_canvas = std::make_unique<gpu::GpuImage>(*exec_.context, c.width, c.height, 4);
        gpu::upload(*rec, *gpu_canvas, canvas);
    }
    for (std::size_t i = 0; i < c.fragments.size(); ++i) {
        const FragmentSpec& spec = c.fragments[i];
        const std::string path = index_path("fragments", i);
        // The source scribble against its source, before a source's segmentation (the slow part).
        const auto check_source_scribble = [&](const ImageF& image) {
            if (spec.mode != Mode::rigid)
                check_near(spec.scribble_source, key_path(key_path(path, "scribbles"), "source"), image.width(),
                           image.height(), "source image");
        };
        std::shared_ptr<const Source> src;
        if (has_source(spec.source)) {
            src = source(spec.source);
            check_source_scribble(src->image);
        } else {
            ImageF image = io::read_image(spec.source).pixels;
            check_source_scribble(image);
            src = segment_source(spec.source, std::move(image), progress);
        }
        if (counted.insert(spec.source).second) {
            result.sources.push_back(spec.source);
            result.sources_cached += src->from_cache;
        }
        const std::shared_ptr<const Extracted> e = extract_at(spec, path, progress);
        used.insert(extraction_key(spec));
        PlacedFragment placed;
        placed.source_index = static_cast<std::size_t>(
            std::find(result.sources.begin(), result.sources.end(), spec.source) - result.sources.begin());
        placed.regions = e->regions;
        placed.bounds = e->bounds;
        const auto& b = placed.bounds;
        if (spec.mode == Mode::rigid &&
            !near_image(0.5 * (b[0] + b[2]) + double(spec.transform.translate[0]),
                        0.5 * (b[1] + b[3]) + double(spec.transform.translate[1]), c.width, c.height))
            fail(key_path(key_path(path, "transform"), "translate"),
                 "moves the fragment's centre more than " + std::to_string(int(kNear)) + " canvas sizes outside the canvas (" +
                     std::to_string(c.width) + "x" + std::to_string(c.height) + ")");
        // The warp and its use: internal refusals (a singular map from a degenerate transform or
        // scribble) name the fragment.
        starting(path + ": warping");
        try {
            placed.warp = fragment_warp(spec, placed.bounds, params_);
            // The crop's origin: source coordinates relative to it.
            ops::InverseWarp local = placed.warp;
            if (local.lines) {
                for (ops::FeatureLinePair& l : local.pairs) {
                    l.source_p[0] -= b[0], l.source_p[1] -= b[1];
                    l.source_q[0] -= b[0], l.source_q[1] -= b[1];
                }
            } else {
                local.affine[2] -= b[0], local.affine[5] -= b[1];
            }
            const float ss = static_cast<float>(e->segmentation().supersample);
            const auto make_crop = [&] {
                return std::make_shared<const ImageF>(segment::dense_fragment_crop(
                    src->image, e->segmentation(), e->fragment, static_cast<int>(b[0]), static_cast<int>(b[1]),
                    static_cast<int>(b[2]), static_cast<int>(b[3])));
            };
            if (i < reuse) {
                if (i + 1 == reuse) {  // fragments 0..i as the last render drew them
                    if (rec) rec->copy(under_gpu_->buffer(), 0, gpu_canvas->buffer(), 0, gpu_canvas->buffer().size());
                    else canvas = under_canvas_;
                }
            } else if (rec) {
                if (!e->gpu_crop) {
                    const std::shared_ptr<const ImageF> crop = e->crop ? e->crop : make_crop();
                    e->gpu_crop = std::make_shared<gpu::GpuImage>(*exec_.context, crop->width(), crop->height(), 4);
                    gpu::upload(*rec, *e->gpu_crop, *crop);  // copied into the recorder's staging now
                    pending.uploads.push_back(e.get());
                }
                ops::morph_over_gpu(*rec, *e->gpu_crop, ss, local, params_.morph, *gpu_canvas);
            } else {
                if (!e->crop) e->crop = make_crop();
                ops::morph_over_cpu(*e->crop, ss, local, params_.morph, canvas);
            }
            if (i + 2 == c.fragments.size()) {
                under_keys_.clear();  // the kept canvas is rewritten: valid again once the render succeeds
                pending.under_keys = &under_keys_;
                if (rec) {
                    if (!under_gpu_ || under_gpu_->width() != c.width || under_gpu_->height() != c.height)
                        under_gpu_ = std::make_unique<gpu::GpuImage>(*exec_.context, c.width, c.height, 4);
                    rec->copy(gpu_canvas->buffer(), 0, under_gpu_->buffer(), 0, gpu_canvas->buffer().size());
                } else {
                    under_canvas_ = canvas;
                }
                new_under_keys.assign(keys.begin(), keys.end() - 1);
            }
            if (svg) {
                auto [it, added] = outline_colours.try_emplace(src.get());
                if (added) it->second = vector::outline_colour(src->seg, src->image);
                vector::VectorParams vp;
                vp.fit = params_.fit;
                vp.regions = placed.regions;
                vp.fragment_mask = &e->fragment.dense_mask;
                vp.outline_colour = it->second;
                vectors.push_back(vector::vectorize(e->segmentation(), vp));
                warp_vectors(vectors.back(), placed.warp, params_.morph, c.width, c.height);
            }
        } catch (const InvalidArgument& err) {
            throw InvalidArgument(path + ": " + err.what());
        }
        result.fragments.push_back(std::move(placed));
    }
    if (svg) result.svg = vector::to_svg(vectors, c.width, c.height, c.background);
    if (rec) {
        gpu::download(*rec, *gpu_canvas, canvas);
        const auto times = rec->submit();
        if (exec_.pass_times) exec_.pass_times->insert(exec_.pass_times->end(), times.begin(), times.end());
    }
    pending.done = true;
    if (!new_under_keys.empty()) under_keys_ = std::move(new_under_keys);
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
    result.warnings.assign(warnings_.begin() + static_cast<std::ptrdiff_t>(warned), warnings_.end());
    if (extracted_.size() > kKeep)
        for (auto it = extracted_.begin(); it != extracted_.end();)
            it = used.count(it->first) ? std::next(it) : extracted_.erase(it);
    return result;
}

}  // namespace celkit::compose
