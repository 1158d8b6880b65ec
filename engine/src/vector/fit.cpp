// Corner detection, staircase smoothing and Schneider's Bezier fitting (vector/fit.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "celkit/vector/fit.hpp"

namespace celkit::vector {

namespace {

// Local maxima of the turn above the threshold, on the lattice vertices of the chain.
std::vector<long> find_corners(const std::vector<LatticePoint>& v, bool closed, long window, double min_turn)
{
    const long n = static_cast<long>(v.size()) - 1;  // cracks
    std::vector<long> corners;
    if (closed) window = std::min(window, (n - 1) / 2);
    if (window < 2 || (!closed && n < 2 * window)) return corners;
    auto at = [&](long j) {
        const long i = closed ? ((j % n) + n) % n : j;
        return Point{static_cast<double>(v[static_cast<std::size_t>(i)].x),
                     static_cast<double>(v[static_cast<std::size_t>(i)].y)};
    };
    const long lo = closed ? 0 : window, hi = closed ? n : n - window + 1;
    std::vector<double> turn(static_cast<std::size_t>(n + 1), 0.0);
    for (long j = lo; j < hi; ++j) {
        const Point a = at(j) - at(j - window), b = at(j + window) - at(j);
        turn[static_cast<std::size_t>(j)] = std::atan2(std::abs(cross(a, b)), dot(a, b));
    }
    auto turn_at = [&](long j) {
        if (closed) return turn[static_cast<std::size_t>(((j % n) + n) % n)];
        return j < lo || j >= hi ? 0.0 : turn[static_cast<std::size_t>(j)];
    };
    for (long j = lo; j < hi; ++j) {
        const double t = turn[static_cast<std::size_t>(j)];
        if (t < min_turn) continue;
        bool peak = true;  // strictly above the earlier neighbours, at least the later ones: one per plateau
        for (long i = 1; i <= window && peak; ++i) peak = t > turn_at(j - i) && t >= turn_at(j + i);
        if (peak) corners.push_back(j);
    }
    return corners;
}

class Fitter {
public:
    Fitter(const std::vector<Point>& points, double tolerance, std::vector<Bezier>& out)
        : p_(points), tol2_(tolerance * tolerance), out_(out)
    {
    }

    // Tangents: t1 leaves points[first] into the curve, t2 leaves points[last] backwards; a zero
    // vector is free (estimated from the points, straight pieces allowed).
    void fit(int first, int last, Point t1, Point t2)
    {
        struct Task {
            int first, last;
            Point t1, t2;
        };
        std::vector<Task> stack{{first, last, t1, t2}};
        while (!stack.empty()) {
            const Task t = stack.back();
            stack.pop_back();
            if (t.last - t.first >= 2 && p_[t.first] == p_[t.last]) {  // a loop: split at its middle first
                const int mid = (t.first + t.last) / 2;
                const Point c = centre_tangent(mid, t.first, t.last);
                stack.push_back({mid, t.last, -1.0 * c, t.t2});
                stack.push_back({t.first, mid, t.t1, c});
                continue;
            }
            int split = 0;
            if (fit_piece(t.first, t.last, t.t1, t.t2, split)) continue;
            const Point c = centre_tangent(split, t.first, t.last);
            stack.push_back({split, t.last, -1.0 * c, t.t2});
            stack.push_back({t.first, split, t.t1, c});
        }
    }

private:
    Point centre_tangent(int i, int first, int last) const
    {
        const int q = std::min({2, i - first, last - i});
        Point c = normalized(p_[i - q] - p_[i + q]);
        if (c == Point{}) c = normalized(p_[first] - p_[last]);
        return c;
    }
    Point end_tangent(int from, int towards) const
    {
        const int step = towards > from ? 1 : -1;
        const int q = std::min(3, std::abs(towards - from));
        Point t = normalized(p_[from + step * q] - p_[from]);
        return t == Point{} ? normalized(p_[towards] - p_[from]) : t;
    }

    // Emits a piece for points [first, last] when one fits, else returns false and the split point.
    bool fit_piece(int first, int last, Point t1, Point t2, int& split)
    {
        const Point a = p_[first], b = p_[last];
        if (last - first == 1) {
            out_.push_back(line_piece(a, b));
            return true;
        }
        if (straight(first, last, t1, t2)) {
            out_.push_back(line_piece(a, b));
            return true;
        }
        if (t1 == Point{}) t1 = end_tangent(first, last);
        if (t2 == Point{}) t2 = end_tangent(last, first);
        std::vector<double> u = chord_parameters(first, last);
        Bezier bez = generate(first, last, u, t1, t2);
        double err = max_error(first, last, u, bez, split);
        if (err < tol2_) {
            out_.push_back(bez);
            return true;
        }
        if (err < 4.0 * tol2_) {
            for (int iter = 0; iter < 8; ++iter) {
                reparameterize(first, last, u, bez);
                bez = generate(first, last, u, t1, t2);
                err = max_error(first, last, u, bez, split);
                if (err < tol2_) {
                    out_.push_back(bez);
                    return true;
                }
            }
        }
        split = std::clamp(split, first + 1, last - 1);
        return false;
    }

    bool straight(int first, int last, Point t1, Point t2) const
    {
        const Point a = p_[first], d = p_[last] - a;
        const double len = length(d);
        if (len == 0.0) return false;
        const Point dir = (1.0 / len) * d;
        constexpr double cos_max = 0.996;  // 5 degrees: a set tangent must agree with the chord
        if (!(t1 == Point{}) && dot(t1, dir) < cos_max) return false;
        if (!(t2 == Point{}) && dot(t2, dir) > -cos_max) return false;
        for (int i = first + 1; i < last; ++i) {
            const Point q = p_[i] - a;
            const double along = dot(q, dir);
            const double off = along < 0.0   ? dot(q, q)
                               : along > len ? dot(p_[i] - p_[last], p_[i] - p_[last])
                                             : cross(dir, q) * cross(dir, q);
            if (off > tol2_) return false;
        }
        return true;
    }

    std::vector<double> chord_parameters(int first, int last) const
    {
        std::vector<double> u(static_cast<std::size_t>(last - first + 1), 0.0);
        for (int i = first + 1; i <= last; ++i)
            u[static_cast<std::size_t>(i - first)] =
                u[static_cast<std::size_t>(i - first - 1)] + length(p_[i] - p_[i - 1]);
        const double total = u.back();
        for (double& x : u) x = total > 0.0 ? x / total : 0.0;
        return u;
    }

    // Least-squares inner control points along the given tangents (Schneider's generateBezier).
    Bezier generate(int first, int last, const std::vector<double>& u, Point t1, Point t2) const
    {
        const Point a = p_[first], b = p_[last];
        double c00 = 0, c01 = 0, c11 = 0, x0 = 0, x1 = 0;
        for (int i = first; i <= last; ++i) {
            const double t = u[static_cast<std::size_t>(i - first)], s = 1.0 - t;
            const double b0 = s * s * s, b1 = 3 * s * s * t, b2 = 3 * s * t * t, b3 = t * t * t;
            const Point a0 = b1 * t1, a1 = b2 * t2;
            c00 += dot(a0, a0);
            c01 += dot(a0, a1);
            c11 += dot(a1, a1);
            const Point rest = p_[i] - ((b0 + b1) * a + (b2 + b3) * b);
            x0 += dot(a0, rest);
            x1 += dot(a1, rest);
        }
        const double det = c00 * c11 - c01 * c01;
        const double seg = length(b - a);
        double al = 0.0, ar = 0.0;
        if (std::abs(det) > 1e-12) {
            al = (x0 * c11 - x1 * c01) / det;
            ar = (c00 * x1 - c01 * x0) / det;
        }
        // Degenerate or runaway handles: Schneider's fallback, a third of the chord.
        const double eps = 1e-6 * seg;
        if (al < eps || ar < eps || al > 2.0 * seg || ar > 2.0 * seg) al = ar = seg / 3.0;
        return {a, a + al * t1, b + ar * t2, b, false};
    }

    double max_error(int first, int last, const std::vector<double>& u, const Bezier& bez, int& split) const
    {
        double worst = 0.0;
        split = (first + last) / 2;
        for (int i = first + 1; i < last; ++i) {
            const Point d = bez.at(u[static_cast<std::size_t>(i - first)]) - p_[i];
            const double e = dot(d, d);
            if (e > worst) {
                worst = e;
                split = i;
            }
        }
        return worst;
    }

    // One Newton step per point on |B(u) - p|^2.
    void reparameterize(int first, int last, std::vector<double>& u, const Bezier& q) const
    {
        const Point d1[3] = {3.0 * (q.p1 - q.p0), 3.0 * (q.p2 - q.p1), 3.0 * (q.p3 - q.p2)};
        const Point d2[2] = {2.0 * (d1[1] - d1[0]), 2.0 * (d1[2] - d1[1])};
        for (int i = first + 1; i < last; ++i) {
            double& t = u[static_cast<std::size_t>(i - first)];
            const double s = 1.0 - t;
            const Point diff = q.at(t) - p_[i];
            const Point q1 = (s * s) * d1[0] + (2 * s * t) * d1[1] + (t * t) * d1[2];
            const Point q2 = s * d2[0] + t * d2[1];
            const double den = dot(q1, q1) + dot(diff, q2);
            if (std::abs(den) > 1e-12) t = std::clamp(t - dot(diff, q1) / den, 0.0, 1.0);
        }
    }

    const std::vector<Point>& p_;
    double tol2_;
    std::vector<Bezier>& out_;
};

void smooth(std::vector<Point>& p, int passes, bool cyclic)
{
    const std::size_t n = p.size();
    if (n < 3) return;
    std::vector<Point> q(n);
    for (int pass = 0; pass < passes; ++pass) {
        q = p;
        for (std::size_t i = cyclic ? 0 : 1; i < (cyclic ? n : n - 1); ++i) {
            const Point& prev = q[(i + n - 1) % n];
            const Point& next = q[(i + 1) % n];
            p[i] = 0.25 * (prev + 2.0 * q[i] + next);
        }
    }
}

}  // namespace

std::vector<Bezier> fit_chain(const CrackChain& chain, int scale, const FitParams& params, int* corner_count)
{
    const std::vector<LatticePoint>& v = chain.vertices;
    const long n = static_cast<long>(v.size()) - 1;
    if (n < 1) throw InvalidArgument("fit_chain: a chain needs two vertices");
    const long window = std::max(2L, std::lround(params.corner_window * scale));
    std::vector<long> corners = find_corners(v, chain.closed, window, params.corner_angle * std::numbers::pi / 180.0);
    if (corner_count) *corner_count = static_cast<int>(corners.size());
    for (std::int32_t p : chain.pinned)  // image corners; the ends of an open chain are fixed anyway
        if (chain.closed || (p > 0 && p < n)) corners.push_back(chain.closed ? p % n : p);
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());

    auto vertex = [&](long j) {
        const LatticePoint& l = v[static_cast<std::size_t>(chain.closed ? j % n : j)];
        return Point{static_cast<double>(l.x), static_cast<double>(l.y)};
    };
    auto midpoint = [&](long j) { return 0.5 * (vertex(j) + vertex(j + 1)); };

    const double tolerance = params.tolerance * scale;  // fitting runs in lattice units
    std::vector<Bezier> pieces;
    std::vector<Point> points;
    Fitter fitter(points, tolerance, pieces);
    if (chain.closed && corners.empty()) {
        // A smooth loop: cyclic smoothing, one tangent at the (arbitrary) start for both ends.
        for (long j = 0; j < n; ++j) points.push_back(midpoint(j));
        smooth(points, params.smoothing, true);
        const std::size_t m = points.size();
        const Point t = normalized(points[1 % m] - points[m - 1]);
        points.push_back(points[0]);
        fitter.fit(0, static_cast<int>(m), t, -1.0 * t);
    } else {
        std::vector<long> fixed;
        if (!chain.closed) fixed.push_back(0);
        fixed.insert(fixed.end(), corners.begin(), corners.end());
        if (chain.closed)
            fixed.push_back(corners.front() + n);
        else
            fixed.push_back(n);
        for (std::size_t k = 0; k + 1 < fixed.size(); ++k) {
            const long a = fixed[k], b = fixed[k + 1];
            points.clear();
            points.push_back(vertex(a));
            for (long j = a; j < b; ++j) points.push_back(midpoint(j));
            points.push_back(vertex(b));
            smooth(points, params.smoothing, false);
            fitter.fit(0, static_cast<int>(points.size()) - 1, {}, {});
        }
    }
    const double inv = 1.0 / scale;
    for (Bezier& b : pieces)
        for (Point* p : {&b.p0, &b.p1, &b.p2, &b.p3}) *p = {round_coordinate(p->x * inv), round_coordinate(p->y * inv)};
    return pieces;
}

}  // namespace celkit::vector
