// Fragment selection (segment/select.hpp): selection files and the region tests on the dense label map.
#include "celkit/segment/select.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "celkit/core/error.hpp"
#include "segment/clip_segment.hpp"
#include "segment/selection_json.hpp"

namespace celkit::segment {

using namespace json_read;

Selection selection_from_json(const json& j, const std::string& path)
{
    object_at(j, path, {"points", "scribbles", "curve", "closed", "force", "cuts"});
    Selection sel;
    if (j.contains("points")) sel.points = pairs_at(j["points"], key_path(path, "points"), 1);
    if (j.contains("scribbles")) {
        const std::string spath = key_path(path, "scribbles");
        const json& scribbles = array_at(j["scribbles"], spath, false);
        for (std::size_t i = 0; i < scribbles.size(); ++i)
            sel.scribbles.push_back(pairs_at(scribbles[i], index_path(spath, i), 1));
    }
    if (j.contains("curve")) sel.curve = pairs_at(j["curve"], key_path(path, "curve"), 2);
    if (j.contains("closed")) {
        if (!j.contains("curve")) fail(key_path(path, "closed"), "only applies to a \"curve\"");
        sel.closed = bool_at(j["closed"], key_path(path, "closed"));
    }
    if (j.contains("cuts")) {
        const std::string cpath = key_path(path, "cuts");
        const json& cuts = array_at(j["cuts"], cpath, false);
        for (std::size_t i = 0; i < cuts.size(); ++i) sel.cuts.push_back(pairs_at(cuts[i], index_path(cpath, i), 2));
    }
    if (j.contains("force")) sel.force = bool_at(j["force"], key_path(path, "force"));
    if (sel.points.empty() && sel.scribbles.empty() && sel.curve.empty())
        fail(path.empty() ? "top level" : path, "selects nothing: give \"points\", \"scribbles\" or a \"curve\"");
    return sel;
}

json_write::ordered selection_to_json(const Selection& s)
{
    using json_write::ordered, json_write::tidy;
    auto points = [](const std::vector<SelectionPoint>& pts) {
        ordered a = ordered::array();
        for (const SelectionPoint& p : pts) a.push_back(ordered::array({tidy(p[0]), tidy(p[1])}));
        return a;
    };
    auto strokes = [&](const std::vector<std::vector<SelectionPoint>>& list) {
        ordered a = ordered::array();
        for (const auto& stroke : list) a.push_back(points(stroke));
        return a;
    };
    ordered j = ordered::object();
    if (!s.points.empty()) j["points"] = points(s.points);
    if (!s.scribbles.empty()) j["scribbles"] = strokes(s.scribbles);
    if (!s.curve.empty()) {
        j["curve"] = points(s.curve);
        if (s.closed) j["closed"] = true;
    }
    if (s.force) j["force"] = true;
    if (!s.cuts.empty()) j["cuts"] = strokes(s.cuts);
    return j;
}

Selection parse_selection(std::string_view json_text)
{
    return selection_from_json(parse_text(json_text), "");
}

Selection load_selection(const std::filesystem::path& file)
{
    const std::string text = read_text_file(file, "selection file");
    try {
        return parse_selection(text);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(file.string() + ": " + e.what());
    }
}

namespace {

class Selector {
public:
    Selector(const Segmentation& s, const SelectParams& params)
        : labels_(s.dense_labels), ss_(static_cast<float>(s.supersample)), w_(labels_.width()), h_(labels_.height()),
          params_(params), hit_(s.regions.size() + 1, 0)
    {
    }

    void point(const SelectionPoint& p, const std::string& path)
    {
        // Range first, in floating point: a huge coordinate must not reach an int conversion.
        const double fx = double(p[0]) * ss_, fy = double(p[1]) * ss_;
        if (!(fx >= 0.0 && fy >= 0.0 && fx < w_ && fy < h_)) outside(p, path);
        const int x = static_cast<int>(fx), y = static_cast<int>(fy);
        if (const int l = labels_.at(x, y); l > 0) {
            hit_[l] = 1;
            return;
        }
        // On an outline: the nearest region pixel within the snap radius.
        const int r = static_cast<int>(std::ceil(params_.snap_radius * ss_));
        long best_d2 = std::numeric_limits<long>::max();
        int best = 0;
        for (int qy = std::max(0, y - r); qy <= std::min(h_ - 1, y + r); ++qy)
            for (int qx = std::max(0, x - r); qx <= std::min(w_ - 1, x + r); ++qx) {
                const long d2 = long(qx - x) * (qx - x) + long(qy - y) * (qy - y);
                if (labels_.at(qx, qy) > 0 && d2 <= long(r) * r && d2 < best_d2) {
                    best_d2 = d2;
                    best = labels_.at(qx, qy);
                }
            }
        hit_[best] = 1;
    }

    [[noreturn]] void outside(const SelectionPoint& p, const std::string& path) const
    {
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + std::string&&.
        std::string problem = "(";
        problem += float_text(p[0]);
        problem += ", ";
        problem += float_text(p[1]);
        problem += ") is outside the image (";
        problem += std::to_string(w_ / static_cast<int>(ss_));
        problem += "x";
        problem += std::to_string(h_ / static_cast<int>(ss_));
        problem += ")";
        fail(path, problem);
    }

    // Regions under a polyline, sampled every half dense pixel; parts outside the image are ignored.
    void polyline(const std::vector<SelectionPoint>& pts, bool closed, std::vector<std::uint8_t>& hit)
    {
        const std::size_t n = pts.size();
        auto sample = [&](double x, double y) {
            if (x >= 0.0 && y >= 0.0 && x < w_ && y < h_) hit[labels_.at(static_cast<int>(x), static_cast<int>(y))] = 1;
        };
        if (n == 1) sample(double(pts[0][0]) * ss_, double(pts[0][1]) * ss_);
        for (std::size_t i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {
            const SelectionPoint& a = pts[i];
            const SelectionPoint& b = pts[(i + 1) % n];
            const double ax = double(a[0]) * ss_, ay = double(a[1]) * ss_, bx = double(b[0]) * ss_, by = double(b[1]) * ss_;
            // The part inside the grid, in steps of half a dense pixel (far-off coordinates cost nothing).
            double t0 = 0.0, t1 = 1.0;
            if (!clip_segment(ax, ay, bx, by, w_, h_, t0, t1)) continue;
            const auto steps = static_cast<long long>(std::ceil(2.0 * std::hypot(bx - ax, by - ay) * (t1 - t0))) + 1;
            for (long long k = 0; k <= steps; ++k) {
                const double t = t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(steps);
                sample(ax + (bx - ax) * t, ay + (by - ay) * t);
            }
        }
    }

    void scribble(const std::vector<SelectionPoint>& pts) { polyline(pts, false, hit_); }

    void closed_curve(const std::vector<SelectionPoint>& pts)
    {
        std::vector<std::int64_t> inside(hit_.size(), 0), area(hit_.size(), 0);
        for (const std::int32_t l : labels_.data()) ++area[l];
        // Non-zero winding scanline fill at dense pixel centres, in double precision: coordinates up to
        // the float range stay finite, and are clamped before any int conversion.
        const std::size_t n = pts.size();
        double y_lo = std::numeric_limits<double>::max(), y_hi = std::numeric_limits<double>::lowest();
        for (const auto& p : pts) {
            y_lo = std::min(y_lo, double(p[1]) * ss_);
            y_hi = std::max(y_hi, double(p[1]) * ss_);
        }
        const int row0 = static_cast<int>(std::clamp(std::floor(y_lo), 0.0, static_cast<double>(h_)));
        const int row1 = static_cast<int>(std::clamp(std::ceil(y_hi), -1.0, static_cast<double>(h_ - 1)));
        auto column = [&](double x) { return static_cast<int>(std::clamp(std::ceil(x - 0.5), 0.0, static_cast<double>(w_))); };
        std::vector<std::pair<double, int>> crossings;
        for (int y = row0; y <= row1; ++y) {
            const double yc = static_cast<double>(y) + 0.5;
            crossings.clear();
            for (std::size_t i = 0; i < n; ++i) {
                const double ax = double(pts[i][0]) * ss_, ay = double(pts[i][1]) * ss_;
                const double bx = double(pts[(i + 1) % n][0]) * ss_, by = double(pts[(i + 1) % n][1]) * ss_;
                if ((ay <= yc) == (by <= yc)) continue;
                const double x = ax + (yc - ay) / (by - ay) * (bx - ax);
                crossings.push_back({x, by > ay ? 1 : -1});
            }
            std::sort(crossings.begin(), crossings.end());
            int winding = 0;
            for (std::size_t c = 0; c + 1 < crossings.size(); ++c) {
                winding += crossings[c].second;
                if (winding == 0) continue;
                // Pixels whose centre lies in [crossings[c], crossings[c + 1]).
                const int x0 = column(crossings[c].first), x1 = column(crossings[c + 1].first);
                for (int x = x0; x < x1; ++x) ++inside[labels_.at(x, y)];
            }
        }
        bool any = false;
        for (std::size_t l = 1; l < hit_.size(); ++l)
            if (area[l] > 0 && static_cast<double>(inside[l]) >= params_.inside_fraction * static_cast<double>(area[l]) &&
                inside[l] > 0) {
                hit_[l] = 1;
                any = true;
            }
        if (!any) polyline(pts, true, hit_);
    }

    const std::vector<std::uint8_t>& hit() const { return hit_; }

private:
    const ImageI32& labels_;
    float ss_;
    int w_, h_;
    SelectParams params_;
    std::vector<std::uint8_t> hit_;  // per label, 0 = outline
};

}  // namespace

std::vector<int> select_regions(const Segmentation& s, const Selection& selection, const SelectParams& params)
{
    if (s.dense_labels.empty()) throw InvalidArgument("select_regions: empty segmentation");
    if (!(params.snap_radius >= 0.0f) || !(params.inside_fraction > 0.0f && params.inside_fraction <= 1.0f))
        throw InvalidArgument("select_regions: snap_radius must be >= 0 and inside_fraction in (0, 1]");
    Selector selector(s, params);
    for (std::size_t i = 0; i < selection.points.size(); ++i)
        selector.point(selection.points[i], index_path("points", i));
    for (const auto& scribble : selection.scribbles) selector.scribble(scribble);
    if (selection.curve.size() == 1) throw InvalidArgument("curve: needs at least 2 points, got 1");
    if (!selection.curve.empty()) {
        if (selection.closed)
            selector.closed_curve(selection.curve);
        else
            selector.scribble(selection.curve);
    }
    std::vector<int> ids;
    int background = 0;
    for (std::size_t l = 1; l < selector.hit().size(); ++l) {
        if (!selector.hit()[l]) continue;
        if (selection.force || s.regions[l - 1].region_class == RegionClass::foreground)
            ids.push_back(static_cast<int>(l));
        else
            ++background;
    }
    if (ids.empty()) {
        if (background > 0)
            throw InvalidArgument("the selection selects no foreground region (it hits " + std::to_string(background) +
                                  " background region" + (background > 1 ? "s" : "") +
                                  "; add \"force\": true to the selection to take them)");
        throw InvalidArgument("the selection selects no region");
    }
    return ids;
}

}  // namespace celkit::segment
