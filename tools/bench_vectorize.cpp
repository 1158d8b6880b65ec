// `celkit bench vectorize`: segmentation and vectorization of a generated cartoon
// (tools/segment_cartoon.hpp) per stage, with node counts and raster error; when potrace was found at
// configure time, potrace traces the same binarized outline layer (the dense outline mask of the same
// segmentation) in the same run, and both outline layers are rasterized by the same rasterizer and
// compared with that mask.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "celkit/core/image_io.hpp"
#include "celkit/vector/quality.hpp"
#include "celkit/vector/svg.hpp"
#include "bench_stages.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "segment_cartoon.hpp"

#ifdef CELKIT_HAVE_POTRACE
#include <potracelib.h>
#endif

namespace celkit::cli {

namespace {

double ms_since(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// Share of each input pixel's dense sub-pixels on the outline: what both tracers try to reproduce.
ImageF outline_coverage(const segment::Segmentation& s)
{
    const int k = s.supersample, w = s.labels.width(), h = s.labels.height();
    ImageF out(w, h, 1);
    for (int y = 0; y < h * k; ++y)
        for (int x = 0; x < w * k; ++x)
            if (s.dense_labels.at(x, y) == 0) out.at(x / k, y / k) += 1.0f / static_cast<float>(k * k);
    return out;
}

// Against the reference coverage: the share of pixels off by more than 0.2, and the area between the
// two layers (sum of |difference|, pixels) per pixel of reference outline.
struct CoverageError {
    double pixels = 0.0, area = 0.0;
};
CoverageError coverage_error(const ImageF& coverage, const ImageF& reference)
{
    long bad = 0;
    double diff = 0.0, ink = 0.0;
    for (std::size_t p = 0; p < reference.plane_size(); ++p) {
        const float d = std::abs(coverage.data()[p] - reference.data()[p]);
        bad += d > 0.2f;
        diff += d;
        ink += reference.data()[p];
    }
    return {static_cast<double>(bad) / static_cast<double>(reference.plane_size()), ink > 0.0 ? diff / ink : 0.0};
}

#ifdef CELKIT_HAVE_POTRACE
struct PotraceResult {
    double ms = 0.0;
    long nodes = 0;
    std::vector<vector::FilledPath> paths;
};

// potrace with its default parameters on the dense outline mask; coordinates scaled to input pixels.
PotraceResult run_potrace(const segment::Segmentation& s)
{
    const int w = s.dense_labels.width(), h = s.dense_labels.height();
    constexpr int bits = 8 * sizeof(potrace_word);
    const int dy = (w + bits - 1) / bits;
    std::vector<potrace_word> map(static_cast<std::size_t>(dy) * h, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (s.dense_labels.at(x, y) == 0)
                map[static_cast<std::size_t>(y) * dy + x / bits] |= potrace_word{1} << (bits - 1 - x % bits);
    potrace_bitmap_t bm{w, h, dy, map.data()};
    potrace_param_t* param = potrace_param_default();
    const auto t0 = std::chrono::steady_clock::now();
    potrace_state_t* st = potrace_trace(param, &bm);
    PotraceResult r;
    r.ms = ms_since(t0);
    if (!st || st->status != POTRACE_STATUS_OK) {
        potrace_param_free(param);
        throw Error("potrace failed");
    }
    vector::FilledPath all;  // every potrace path, outer and hole, as one even-odd path
    all.rule = vector::FillRule::evenodd;
    const double k = 1.0 / s.supersample;
    auto pt = [k](const potrace_dpoint_t& p) { return vector::Point{p.x * k, p.y * k}; };
    for (potrace_path_t* p = st->plist; p; p = p->next) {
        const potrace_curve_t& c = p->curve;
        std::vector<vector::Bezier> sub;
        vector::Point cur = pt(c.c[c.n - 1][2]);
        for (int i = 0; i < c.n; ++i) {
            if (c.tag[i] == POTRACE_CURVETO) {
                sub.push_back({cur, pt(c.c[i][0]), pt(c.c[i][1]), pt(c.c[i][2]), false});
                ++r.nodes;
            } else {
                sub.push_back(vector::line_piece(cur, pt(c.c[i][1])));
                sub.push_back(vector::line_piece(pt(c.c[i][1]), pt(c.c[i][2])));
                r.nodes += 2;
            }
            cur = pt(c.c[i][2]);
        }
        all.subpaths.push_back(std::move(sub));
    }
    r.paths.push_back(std::move(all));
    potrace_state_free(st);
    potrace_param_free(param);
    return r;
}
#endif

}  // namespace

namespace {

struct OutlineRow {
    double tolerance = 0.0;
    long nodes = 0;
    CoverageError error;
};

// celkit's outline layer at one tolerance: nodes and error against the mask.
// `done`: the vectorization at params' own tolerance, reused rather than run again.
OutlineRow outline_row(const segment::Segmentation& s, const vector::VectorParams& params, double tolerance,
                       const ImageF& reference, const vector::VectorImage& done)
{
    vector::VectorParams p = params;
    p.fit.tolerance = tolerance;
    const vector::VectorImage v = tolerance == params.fit.tolerance ? done : vector::vectorize(s, p);
    OutlineRow row{tolerance, 0, {}};
    for (const vector::Shape& shape : v.shapes)
        if (shape.layer == vector::Layer::outline)
            for (const auto& sub : vector::subpaths(v, shape)) row.nodes += static_cast<long>(sub.size());
    const vector::Raster raster =
        vector::rasterize(vector::filled_paths(v, true), reference.width(), reference.height(), {});
    row.error = coverage_error(raster.coverage, reference);
    return row;
}

void print_row(const char* name, const OutlineRow& r)
{
    std::printf("    %-34s nodes %8ld  pixels %.3f%%  area %.4f\n", name, r.nodes, 100.0 * r.error.pixels,
                r.error.area);
}

void bench_one(const std::string& title, const ImageF& image, const ops::Exec& exec, int repeat)
{
    const int w = image.width(), h = image.height();
    const segment::Segmentation s = segment::segment(image, {}, exec);
    double segment_ms = 0.0;
    for (const auto& t : s.times) segment_ms += t.ms;
    vector::VectorParams params;
    params.outline_colour = vector::outline_colour(s, image);

    std::vector<std::string> names;
    std::map<std::string, std::vector<double>> ms;
    vector::VectorImage v;
    for (int r = 0; r < repeat; ++r) {
        const BenchStage stage(title, r + 1, repeat);
        v = vector::vectorize(s, params);
        const double total = add_stage_times(v.times, names, ms);
        const auto t0 = std::chrono::steady_clock::now();
        const std::string svg = vector::to_svg(v);
        ms["svg writing"].push_back(ms_since(t0));
        ms["total"].push_back(total + ms["svg writing"].back());
    }
    names.push_back("svg writing");
    names.push_back("total");
    const auto t0 = std::chrono::steady_clock::now();
    const vector::Quality q = vector::measure_quality(v, image);
    const double raster_ms = ms_since(t0);
    const vector::VectorCounts n = vector::count(v);

    std::printf("\n%s: %dx%d (dense %dx%d), %zu regions, segmentation %.1f ms\n", title.c_str(), w, h,
                s.supersample * w, s.supersample * h, s.regions.size(), segment_ms);
    for (const std::string& name : names) std::printf("  %-20s %10.1f\n", name.c_str(), median(ms[name]));
    std::printf("  %-20s %10.1f\n", "rasterize (measure)", raster_ms);
    std::printf("  paths %ld, Bezier segments %ld (fitted %ld), nodes %ld, corners %d (tolerance %.4g)\n", n.paths,
                n.segments, n.fitted, n.nodes, v.corners, params.fit.tolerance);
    std::printf("  raster error vs input %.2f%% (pixels off by > 0.15), gap pixels %ld\n", 100.0 * q.raster_error,
                q.gap_pixels);

    // Outline layer alone, ours at several tolerances against potrace on the same mask.
    const ImageF reference = outline_coverage(s);
    std::printf(
        "  outline layer vs the dense outline mask: pixels off by > 0.2 coverage, and area between\n"
        "  the layers per unit of outline area:\n");
    std::vector<OutlineRow> rows;
    for (double tolerance : {0.5, 0.25, 0.1, 0.0625, 0.05}) {
        rows.push_back(outline_row(s, params, tolerance, reference, v));
        char name[48];
        std::snprintf(name, sizeof name, "celkit (tolerance %.4g)", tolerance);
        print_row(name, rows.back());
    }
#ifdef CELKIT_HAVE_POTRACE
    const PotraceResult pr = run_potrace(s);
    const CoverageError e = coverage_error(vector::rasterize(pr.paths, w, h, {}).coverage, reference);
    std::printf("    %-34s nodes %8ld  pixels %.3f%%  area %.4f  (%.1f ms)\n", "potrace (defaults)", pr.nodes,
                100.0 * e.pixels, e.area, pr.ms);
    // The comparison at equal node count: the tolerance that gives potrace's node count (within 2 %),
    // bracketed and then bisected in log(tolerance).
    auto close_enough = [&](const OutlineRow& r) {
        return std::abs(r.nodes - pr.nodes) <= std::max(2L, pr.nodes / 50);
    };
    OutlineRow coarse = rows.front(), fine = rows.back();  // fewer, more nodes than potrace
    for (const OutlineRow& r : rows) {
        if (r.nodes <= pr.nodes && r.tolerance < coarse.tolerance) coarse = r;
        if (r.nodes >= pr.nodes && (fine.nodes < pr.nodes || r.tolerance > fine.tolerance)) fine = r;
    }
    while (fine.nodes < pr.nodes && fine.tolerance > 0.01) {
        coarse = fine;
        fine = outline_row(s, params, 0.5 * fine.tolerance, reference, v);
        rows.push_back(fine);
    }
    for (int step = 0; step < 8 && coarse.nodes <= pr.nodes && fine.nodes >= pr.nodes; ++step) {
        if (close_enough(coarse) || close_enough(fine)) break;
        const OutlineRow mid = outline_row(s, params, std::sqrt(coarse.tolerance * fine.tolerance), reference, v);
        rows.push_back(mid);
        (mid.nodes < pr.nodes ? coarse : fine) = mid;
    }
    const OutlineRow* match = nullptr;
    for (const OutlineRow& r : rows)
        if (!match || std::abs(r.nodes - pr.nodes) < std::abs(match->nodes - pr.nodes)) match = &r;
    char name[48];
    std::snprintf(name, sizeof name, "celkit, potrace's nodes (tol %.3f)", match->tolerance);
    print_row(name, *match);
    std::printf("    at that node count, area error celkit / potrace = %.2f\n",
                e.area > 0.0 ? match->error.area / e.area : 0.0);
#else
    std::printf("    potrace: not found at configure time (install libpotrace-dev)\n");
#endif
    std::fflush(stdout);
}

}  // namespace

int run_bench_vectorize(const std::vector<std::string>& images, const std::vector<std::pair<int, int>>& sizes,
                        int repeat)
{
    std::unique_ptr<gpu::Context> context;
    BackendChoice choice;
    const ops::Exec exec = choice.resolve(context);
    std::printf("segmentation on %s; vectorization CPU single-threaded; medians of %d run(s), ms per stage\n",
                exec.backend == ops::Backend::gpu ? context->caps().name.c_str() : "cpu", repeat);
    for (const std::string& path : images) bench_one(path, io::read_image(path).pixels, exec, repeat);
    for (auto [w, h] : sizes) {
        sample::CartoonOptions options;
        options.width = w;
        options.height = h;
        bench_one("generated cartoon", sample::make_cartoon(options, sample::default_cartoon_shapes()).image, exec,
                  repeat);
    }
    return 0;
}

}  // namespace celkit::cli
