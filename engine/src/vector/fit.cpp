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

// A piece of the fit and the points [first, last] it approximates.
struct Piece {
    Bezier bezier;
    int first = 0, last = 0;
};

Point start_direction(const Bezier& b)
{
    const Point t = normalized(b.p1 - b.p0);
    return t == Point{} ? normalized(b.p3 - b.p0) : t;
}
Point end_direction(const Bezier& b)
{
    const Point t = normalized(b.p2 - b.p3);
    return t == Point{} ? normalized(b.p0 - b.p3) : t;
}

// Solves the small symmetric system a x = b (n <= 4) by Gaussian elimination with partial pivoting.
bool solve(double a[4][4], double b[4], int n)
{
    for (int c = 0; c < n; ++c) {
        int pivot = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
        if (std::abs(a[pivot][c]) < 1e-12) return false;
        std::swap(a[c], a[pivot]);
        std::swap(b[c], b[pivot]);
        for (int r = c + 1; r < n; ++r) {
            const double f = a[r][c] / a[c][c];
            for (int k = c; k < n; ++k) a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int c = n - 1; c >= 0; --c) {
        for (int k = c + 1; k < n; ++k) b[c] -= a[c][k] * b[k];
        b[c] /= a[c][c];
    }
    return true;
}

// Schneider's algorithm on a run of points, with three changes that spend the tolerance on fewer,
// longer pieces: a handle at a fixed end (corner, junction) is free, as no neighbour shares its
// tangent; the tangent at a split comes from a window of the points, not the two nearest; and a last
// pass joins neighbours whose union still fits, as potrace's curve optimisation does.
class Fitter {
public:
    Fitter(const std::vector<Point>& points, double tolerance, int tangent_window)
        : p_(points), tol_(tolerance), tol2_(tolerance * tolerance), window_(tangent_window)
    {
    }

    // Tangents: t1 leaves points[first] into the curve, t2 leaves points[last] backwards; a zero
    // vector is free (the fit chooses the handle; straight pieces allowed).
    std::vector<Piece> fit(int first, int last, Point t1, Point t2) const
    {
        struct Task {
            int first, last;
            Point t1, t2;
        };
        std::vector<Piece> out;
        std::vector<Task> stack{{first, last, t1, t2}};
        while (!stack.empty()) {
            const Task t = stack.back();
            stack.pop_back();
            int split = (t.first + t.last) / 2;
            Piece piece;
            // A loop is split at its middle first: its chord is empty.
            const bool loop = t.last - t.first >= 2 && p_[t.first] == p_[t.last];
            if (!loop && fit_piece(t.first, t.last, t.t1, t.t2, piece, &split)) {
                out.push_back(piece);
                continue;
            }
            const Point c = centre_tangent(split, t.first, t.last);
            stack.push_back({split, t.last, -1.0 * c, t.t2});
            stack.push_back({t.first, split, t.t1, c});
        }
        join(out, t1, t2);
        return out;
    }

private:
    // One greedy pass: each piece is joined to the one before it while their union fits with the
    // pair's outer tangents, which keeps G1 with the pieces beside them.
    void join(std::vector<Piece>& pieces, Point t1, Point t2) const
    {
        if (pieces.size() < 2) return;
        const int run_first = pieces.front().first, run_last = pieces.back().last;
        std::vector<Piece> out{pieces.front()};
        for (std::size_t k = 1; k < pieces.size(); ++k) {
            const Piece& a = out.back();
            const Piece& b = pieces[k];
            const Point s = a.first == run_first ? t1 : start_direction(a.bezier);
            const Point e = b.last == run_last ? t2 : end_direction(b.bezier);
            Piece joined;
            if (!(p_[a.first] == p_[b.last]) && fit_piece(a.first, b.last, s, e, joined, nullptr))
                out.back() = joined;
            else
                out.push_back(b);
        }
        pieces = std::move(out);
    }

    Point centre_tangent(int i, int first, int last) const
    {
        const int q = std::min({window_, i - first, last - i});
        Point c = normalized(p_[i - q] - p_[i + q]);
        if (c == Point{}) c = normalized(p_[first] - p_[last]);
        return c;
    }

    // A piece for points [first, last] when one fits; else false and, when asked, the split point.
    bool fit_piece(int first, int last, Point t1, Point t2, Piece& out, int* split) const
    {
        const Point a = p_[first], b = p_[last];
        out.first = first;
        out.last = last;
        if (last - first == 1 || straight(first, last, t1, t2)) {
            out.bezier = line_piece(a, b);
            return true;
        }
        std::vector<double> u = chord_parameters(first, last);
        Bezier bez = generate(first, last, u, t1, t2);
        int worst_at = 0;
        double err = max_error(first, last, u, bez, worst_at);
        // Newton steps while they help; far from the tolerance they rarely do.
        for (int iter = 0; iter < 12 && err >= tol2_ && err < 16.0 * tol2_; ++iter) {
            reparameterize(first, last, u, bez);
            const Bezier next = generate(first, last, u, t1, t2);
            int next_at = 0;
            const double e = max_error(first, last, u, next, next_at);
            if (e > 0.99 * err) {
                if (e < err) bez = next, err = e, worst_at = next_at;
                break;
            }
            bez = next;
            err = e;
            worst_at = next_at;
        }
        if (err < tol2_) {
            out.bezier = bez;
            return true;
        }
        if (digital_line(first, last, t1, t2)) {
            out.bezier = line_piece(a, b);
            return true;
        }
        if (split) *split = std::clamp(worst_at, first + 1, last - 1);
        return false;
    }

    // Points within the tolerance of the chord (beyond an end: of that end).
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

    // A digital straight edge, tried when no cubic fits: its points lie within the tolerance of a line
    // (their principal axis), and its
    // fixed ends and their neighbours within one input pixel within the digitization band of that line
    // plus the tolerance. The ends are lattice vertices: a lattice pixel spans |dx| + |dy| across a
    // line of direction (dx, dy), so the corner of a digital straight edge may lie half that off its
    // side, and the low-pass moves neither it nor much of its neighbours.
    bool digital_line(int first, int last, Point t1, Point t2) const
    {
        const Point a = p_[first], d = p_[last] - a;
        const double len = length(d);
        if (len == 0.0) return false;
        const Point dir = (1.0 / len) * d;
        constexpr double cos_max = 0.996;
        if (!(t1 == Point{}) && dot(t1, dir) < cos_max) return false;
        if (!(t2 == Point{}) && dot(t2, dir) > -cos_max) return false;
        for (int i = first + 1; i < last; ++i) {  // no point beyond the ends
            const double along = dot(p_[i] - a, dir);
            if (along < -tol_ || along > len + tol_) return false;
        }
        // The principal axis of all points, ends included (they count once each).
        Point c{};
        for (int i = first; i <= last; ++i) c = c + p_[i];
        c = (1.0 / (last - first + 1)) * c;
        double sxx = 0.0, sxy = 0.0, syy = 0.0;
        for (int i = first; i <= last; ++i) {
            const Point q = p_[i] - c;
            sxx += q.x * q.x;
            sxy += q.x * q.y;
            syy += q.y * q.y;
        }
        const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
        const Point axis{std::cos(angle), std::sin(angle)};
        const double band = 0.5 * (std::abs(axis.x) + std::abs(axis.y)) + tol_;
        for (int i = first; i <= last; ++i) {
            const bool near_end = std::min(i - first, last - i) < window_;  // the ends pull their neighbours
            if (std::abs(cross(axis, p_[i] - c)) > (near_end ? band : tol_)) return false;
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

    // Least-squares inner control points: along a set tangent the handle length is the unknown, at a
    // free end both coordinates of the control point are. Runaway or backward handles fall back to
    // Schneider's third of the chord along the points' own end directions.
    Bezier generate(int first, int last, const std::vector<double>& u, Point t1, Point t2) const
    {
        const Point a = p_[first], b = p_[last];
        const bool free1 = t1 == Point{}, free2 = t2 == Point{};
        const int n1 = free1 ? 2 : 1, n = n1 + (free2 ? 2 : 1);
        double m[4][4] = {}, r[4] = {};
        for (int i = first; i <= last; ++i) {
            const double t = u[static_cast<std::size_t>(i - first)], s = 1.0 - t;
            const double b0 = s * s * s, b1 = 3 * s * s * t, b2 = 3 * s * t * t, b3 = t * t * t;
            // B(t) = base + sum_k x_k col_k
            Point col[4];
            Point base = b0 * a + b3 * b;
            if (free1) {
                col[0] = {b1, 0.0};
                col[1] = {0.0, b1};
            } else {
                base = base + b1 * a;
                col[0] = b1 * t1;
            }
            if (free2) {
                col[n1] = {b2, 0.0};
                col[n1 + 1] = {0.0, b2};
            } else {
                base = base + b2 * b;
                col[n1] = b2 * t2;
            }
            const Point rest = p_[i] - base;
            for (int k = 0; k < n; ++k) {
                for (int l = 0; l < n; ++l) m[k][l] += dot(col[k], col[l]);
                r[k] += dot(col[k], rest);
            }
        }
        const double seg = length(b - a);
        Point p1 = a + (seg / 3.0) * (free1 ? end_tangent(first, last) : t1);
        Point p2 = b + (seg / 3.0) * (free2 ? end_tangent(last, first) : t2);
        if (solve(m, r, n)) {
            const Point q1 = free1 ? Point{r[0], r[1]} : a + r[0] * t1;
            const Point q2 = free2 ? Point{r[n1], r[n1 + 1]} : b + r[n1] * t2;
            const Point h1 = q1 - a, h2 = q2 - b, chord = b - a;
            const double l1 = length(h1), l2 = length(h2), eps = 1e-6 * seg;
            const bool sane = l1 > eps && l2 > eps && l1 < 2.0 * seg && l2 < 2.0 * seg &&
                              (free1 ? dot(h1, chord) > 0.0 : r[0] > 0.0) &&
                              (free2 ? dot(h2, chord) < 0.0 : r[n1] > 0.0);
            if (sane) {
                p1 = q1;
                p2 = q2;
            }
        }
        return {a, p1, p2, b, false};
    }

    Point end_tangent(int from, int towards) const
    {
        const int step = towards > from ? 1 : -1;
        const int q = std::min(window_, std::abs(towards - from));
        const Point t = normalized(p_[from + step * q] - p_[from]);
        return t == Point{} ? normalized(p_[towards] - p_[from]) : t;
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
    double tol_, tol2_;
    int window_;
};

// [1 2 1] passes, twiced (Tukey): the points become S p + S (p - S p), which keeps the low-pass of S
// but not its first-order shrinking of tight curves (small dots, the round ends of strokes).
void binomial(std::vector<Point>& p, int passes, bool cyclic)
{
    const std::size_t n = p.size();
    std::vector<Point> q(n);
    for (int pass = 0; pass < passes; ++pass) {
        q = p;
        for (std::size_t i = cyclic ? 0 : 1; i < (cyclic ? n : n - 1); ++i)
            p[i] = 0.25 * (q[(i + n - 1) % n] + 2.0 * q[i] + q[(i + 1) % n]);
    }
}
// At most `passes`, and few enough on a short run of n points that its lowest mode (the size of a
// small dot) keeps about 98 % of its amplitude: k passes damp a loop's by k pi^2 / n^2, twicing squares
// that. Open runs (the sides of a dot split at its corners) get the same bound: their quarter-size
// damping in theory did shrink 1-px dots by a third in practice.
void smooth(std::vector<Point>& p, int passes, bool cyclic)
{
    const double n = static_cast<double>(p.size());
    passes = std::min(passes, static_cast<int>(n * n / 70.0));
    if (p.size() < 3 || passes < 1) return;
    std::vector<Point> s = p;
    binomial(s, passes, cyclic);
    std::vector<Point> rest(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) rest[i] = p[i] - s[i];
    binomial(rest, passes, cyclic);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = s[i] + rest[i];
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
    const Fitter fitter(points, tolerance, std::max(2, scale));
    auto emit = [&](const std::vector<Piece>& run) {
        for (const Piece& p : run) pieces.push_back(p.bezier);
    };
    if (chain.closed && corners.empty()) {
        // A smooth loop: cyclic smoothing, one tangent at the (arbitrary) start for both ends.
        for (long j = 0; j < n; ++j) points.push_back(midpoint(j));
        smooth(points, params.smoothing, true);
        const std::size_t m = points.size();
        const Point t = normalized(points[1 % m] - points[m - 1]);
        points.push_back(points[0]);
        emit(fitter.fit(0, static_cast<int>(m), t, -1.0 * t));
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
            emit(fitter.fit(0, static_cast<int>(points.size()) - 1, {}, {}));
        }
    }
    const double inv = 1.0 / scale;
    for (Bezier& b : pieces)
        for (Point* p : {&b.p0, &b.p1, &b.p2, &b.p3}) *p = {round_coordinate(p->x * inv), round_coordinate(p->y * inv)};
    return pieces;
}

}  // namespace celkit::vector
