// Scanline rasterizer for filled Bezier paths (vector/raster.hpp).
#include <algorithm>
#include <cmath>

#include "celkit/vector/raster.hpp"

namespace celkit::vector {

namespace {

struct Edge {
    double x0, y0, x1, y1;  // y0 < y1
    int dir;                // +1: the path runs downwards here
    int path;
    long row_begin, row_end;  // sample rows [begin, end) whose centre line crosses the edge
};

bool before(Point a, Point b)
{
    return a.x < b.x || (a.x == b.x && a.y < b.y);
}

// Flattened with Wang's bound on the segment count; evaluated from the lexicographically smaller end
// so that a curve and its reverse give bit-identical points.
void flatten(const Bezier& b, double flatness, std::vector<Point>& out)
{
    if (b.line) {
        out.push_back(b.p3);
        return;
    }
    const bool flip = before(b.p3, b.p0);
    const Bezier c = flip ? b.reversed() : b;
    const double m = std::max(length(c.p0 - 2.0 * c.p1 + c.p2), length(c.p1 - 2.0 * c.p2 + c.p3));
    const int n = std::clamp(static_cast<int>(std::ceil(std::sqrt(0.75 * m / flatness))), 1, 1024);
    std::vector<Point> pts(static_cast<std::size_t>(n) + 1);
    for (int i = 0; i <= n; ++i) pts[static_cast<std::size_t>(i)] = i == 0 ? c.p0 : i == n ? c.p3 : c.at(double(i) / n);
    if (flip) std::reverse(pts.begin(), pts.end());
    out.insert(out.end(), pts.begin() + 1, pts.end());
}

}  // namespace

Raster rasterize(const std::vector<FilledPath>& paths, int width, int height, const RasterParams& params)
{
    const int s = params.samples;
    if (s < 1 || s > 16) throw InvalidArgument("rasterize: samples must be 1..16");
    const long rows = static_cast<long>(height) * s, cols = static_cast<long>(width) * s;
    std::vector<Edge> edges;
    std::vector<Point> poly;
    for (std::size_t pi = 0; pi < paths.size(); ++pi)
        for (const std::vector<Bezier>& sub : paths[pi].subpaths) {
            if (sub.empty()) continue;
            poly.assign(1, sub.front().p0);
            for (const Bezier& b : sub) flatten(b, params.flatness, poly);
            poly.push_back(sub.front().p0);  // closes the subpath (a no-op edge when it already is)
            for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
                Point a = poly[i], b = poly[i + 1];
                if (a.y == b.y) continue;
                const int dir = a.y < b.y ? 1 : -1;
                if (dir < 0) std::swap(a, b);
                const auto row = [s](double y) { return static_cast<long>(std::ceil(y * s - 0.5)); };
                Edge e{a.x, a.y, b.x, b.y, dir, static_cast<int>(pi), std::max(0L, row(a.y)), std::min(rows, row(b.y))};
                if (e.row_begin < e.row_end) edges.push_back(e);
            }
        }
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.row_begin < b.row_begin; });

    Raster out{ImageF(width, height, 3), ImageF(width, height, 1), 0};
    struct Crossing {
        double x;
        int path, dir;
    };
    std::vector<int> active, owner(static_cast<std::size_t>(cols)), winding(paths.size(), 0), inside;
    std::vector<Crossing> crossings;
    std::vector<double> acc(static_cast<std::size_t>(width) * 3);
    std::vector<int> covered(static_cast<std::size_t>(width));
    std::size_t next = 0;
    const double inv = 1.0 / s;
    for (long r = 0; r < rows; ++r) {
        while (next < edges.size() && edges[next].row_begin <= r) active.push_back(static_cast<int>(next++));
        std::erase_if(active, [&](int e) { return edges[static_cast<std::size_t>(e)].row_end <= r; });
        const double ys = (static_cast<double>(r) + 0.5) * inv;
        crossings.clear();
        for (int ei : active) {
            const Edge& e = edges[static_cast<std::size_t>(ei)];
            crossings.push_back({e.x0 + (ys - e.y0) * (e.x1 - e.x0) / (e.y1 - e.y0), e.path, e.dir});
        }
        std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) { return a.x < b.x; });
        std::fill(owner.begin(), owner.end(), -1);
        inside.clear();
        for (std::size_t k = 0; k < crossings.size(); ++k) {
            const Crossing& c = crossings[k];
            int& w = winding[static_cast<std::size_t>(c.path)];
            const bool evenodd = paths[static_cast<std::size_t>(c.path)].rule == FillRule::evenodd;
            const bool was = evenodd ? (w & 1) != 0 : w != 0;
            w += c.dir;
            const bool is = evenodd ? (w & 1) != 0 : w != 0;
            if (was && !is) std::erase(inside, c.path);
            if (!was && is) inside.push_back(c.path);
            if (inside.empty() || k + 1 == crossings.size()) continue;
            const int top = *std::max_element(inside.begin(), inside.end());
            const long c0 = std::max(0L, static_cast<long>(std::ceil(c.x * s - 0.5)));
            const long c1 = std::min(cols, static_cast<long>(std::ceil(crossings[k + 1].x * s - 0.5)));
            for (long col = c0; col < c1; ++col) owner[static_cast<std::size_t>(col)] = top;
        }
        for (int p : inside) winding[static_cast<std::size_t>(p)] = 0;  // only an unclosed path leaves any
        for (long col = 0; col < cols; ++col) {
            const int o = owner[static_cast<std::size_t>(col)];
            if (o < 0) continue;
            const std::size_t px = static_cast<std::size_t>(col / s);
            ++covered[px];
            for (std::size_t ch = 0; ch < 3; ++ch) acc[px * 3 + ch] += paths[static_cast<std::size_t>(o)].colour[ch];
        }
        if ((r + 1) % s) continue;
        const int y = static_cast<int>(r / s);
        const double n = static_cast<double>(s) * s;
        for (int x = 0; x < width; ++x) {
            const std::size_t px = static_cast<std::size_t>(x);
            for (int ch = 0; ch < 3; ++ch)
                out.colour.at(x, y, ch) = static_cast<float>(acc[px * 3 + static_cast<std::size_t>(ch)] / n);
            out.coverage.at(x, y) = static_cast<float>(covered[px] / n);
            if (covered[px] < s * s) ++out.gap_pixels;
        }
        std::fill(acc.begin(), acc.end(), 0.0);
        std::fill(covered.begin(), covered.end(), 0);
    }
    return out;
}

double raster_error(const ImageF& raster_rgb, const ImageF& image, float threshold)
{
    if (raster_rgb.width() != image.width() || raster_rgb.height() != image.height() || raster_rgb.channels() != 3)
        throw InvalidArgument("raster_error: the raster and the image differ in size");
    const int ch = image.channels();
    long bad = 0;
    for (std::size_t p = 0; p < image.plane_size(); ++p) {
        const float a = ch == 2 || ch == 4 ? image.plane(ch - 1)[p] : 1.0f;
        float worst = 0.0f;
        for (int c = 0; c < 3; ++c) {
            const float v = image.plane(ch >= 3 ? c : 0)[p] * a + (1.0f - a);
            worst = std::max(worst, std::abs(v - raster_rgb.plane(c)[p]));
        }
        bad += worst > threshold;
    }
    return static_cast<double>(bad) / static_cast<double>(image.plane_size());
}

}  // namespace celkit::vector
