// Plane geometry of the vectorizer: points and cubic Bezier pieces (a straight piece is a cubic whose
// inner control points lie at 1/3 and 2/3 of its chord, flagged so the SVG writes it as a line).
#pragma once

#include <cmath>

namespace celkit::vector {

struct Point {
    double x = 0.0, y = 0.0;
};
inline Point operator+(Point a, Point b)
{
    return {a.x + b.x, a.y + b.y};
}
inline Point operator-(Point a, Point b)
{
    return {a.x - b.x, a.y - b.y};
}
inline Point operator*(double s, Point a)
{
    return {s * a.x, s * a.y};
}
inline bool operator==(Point a, Point b)
{
    return a.x == b.x && a.y == b.y;
}
inline double dot(Point a, Point b)
{
    return a.x * b.x + a.y * b.y;
}
inline double cross(Point a, Point b)
{
    return a.x * b.y - a.y * b.x;
}
inline double length(Point a)
{
    return std::sqrt(dot(a, a));
}
inline Point normalized(Point a)
{
    const double l = length(a);
    return l > 0.0 ? Point{a.x / l, a.y / l} : Point{};
}

struct Bezier {
    Point p0, p1, p2, p3;
    bool line = false;  // a straight piece (p1, p2 on the chord)

    Point at(double t) const
    {
        const double s = 1.0 - t;
        return (s * s * s) * p0 + (3.0 * s * s * t) * p1 + (3.0 * s * t * t) * p2 + (t * t * t) * p3;
    }
    Bezier reversed() const { return {p3, p2, p1, p0, line}; }
};

inline Bezier line_piece(Point a, Point b)
{
    return {a, a + (1.0 / 3.0) * (b - a), a + (2.0 / 3.0) * (b - a), b, true};
}

}  // namespace celkit::vector
