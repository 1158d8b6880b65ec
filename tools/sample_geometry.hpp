// Small geometry and fixed-seed noise shared by the sample generator's drawing and textures
// (tools/make_sample.cpp, tools/sample_textures.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <span>

namespace celkit::sample {

// ---- small 2-D geometry -------------------------------------------------------------------------------

struct Vec2 {
    double x = 0.0;
    double y = 0.0;
};
inline Vec2 operator+(Vec2 a, Vec2 b)
{
    return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b)
{
    return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator*(Vec2 a, double s)
{
    return {a.x * s, a.y * s};
}
inline double dot(Vec2 a, Vec2 b)
{
    return a.x * b.x + a.y * b.y;
}
inline double length(Vec2 a)
{
    return std::sqrt(dot(a, a));
}
inline double clamp01(double v)
{
    return std::clamp(v, 0.0, 1.0);
}
inline double mix(double a, double b, double t)
{
    return a + (b - a) * t;
}
inline double smooth(double t)
{
    return t * t * (3.0 - 2.0 * t);
}  // t in [0, 1]

inline double radians(double degrees)
{
    return degrees * std::numbers::pi / 180.0;
}

// p -> R p + t (a rotation and a translation).
struct Rigid {
    double c = 1.0, s = 0.0;
    Vec2 t;
    Vec2 apply(Vec2 p) const { return {c * p.x - s * p.y + t.x, s * p.x + c * p.y + t.y}; }
    Rigid inverse() const { return {c, -s, {-(c * t.x + s * t.y), -(-s * t.x + c * t.y)}}; }
};

inline Rigid compose(const Rigid& a, const Rigid& b)  // a after b
{
    return {a.c * b.c - a.s * b.s, a.s * b.c + a.c * b.s, a.apply(b.t)};
}

inline Rigid translation(Vec2 v)
{
    return {1.0, 0.0, v};
}

// Rotation by `degrees` about `pivot` (y points down, so positive angles turn clockwise on screen).
inline Rigid rotation_about(Vec2 pivot, double degrees)
{
    const double c = std::cos(radians(degrees)), s = std::sin(radians(degrees));
    return {c, s, pivot - Vec2{c * pivot.x - s * pivot.y, s * pivot.x + c * pivot.y}};
}

// ---- fixed-seed hash noise ----------------------------------------------------------------------------

inline std::uint32_t hash(std::uint32_t x, std::uint32_t y, std::uint32_t seed)
{
    std::uint32_t h = seed * 0x9E3779B9u ^ x * 0x85EBCA6Bu ^ (y + 0x68E31DA4u) * 0xC2B2AE35u;
    h ^= h >> 16;
    h *= 0x7FEB352Du;
    h ^= h >> 15;
    h *= 0x846CA68Bu;
    h ^= h >> 16;
    return h;
}

inline double hash_unit(int x, int y, std::uint32_t seed)  // in [-1, 1]
{
    return static_cast<double>(hash(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), seed)) /
               2147483647.5 -
           1.0;
}

// Value noise in [-1, 1] with quintic interpolation; period > 0 wraps the lattice (tileable).
inline double value_noise(double x, double y, std::uint32_t seed, int period = 0)
{
    const double fx = std::floor(x), fy = std::floor(y);
    const double u = x - fx, v = y - fy;
    const double su = u * u * u * (u * (u * 6.0 - 15.0) + 10.0), sv = v * v * v * (v * (v * 6.0 - 15.0) + 10.0);
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    auto at = [&](int a, int b) {
        if (period > 0) {
            a = ((a % period) + period) % period;
            b = ((b % period) + period) % period;
        }
        return hash_unit(a, b, seed);
    };
    return mix(mix(at(i, j), at(i + 1, j), su), mix(at(i, j + 1), at(i + 1, j + 1), su), sv);
}

// ---- signed distances (negative inside) ---------------------------------------------------------------

// Ellipse, the usual first-order approximation (exact on the axes, close to Euclidean near the curve).
inline double sd_ellipse(Vec2 p, Vec2 c, double rx, double ry)
{
    const Vec2 q = p - c;
    const double k0 = std::hypot(q.x / rx, q.y / ry), k1 = std::hypot(q.x / (rx * rx), q.y / (ry * ry));
    return k1 > 0.0 ? k0 * (k0 - 1.0) / k1 : -std::min(rx, ry);
}

// Segment a-b with a radius going linearly from ra to rb (a tapered capsule).
inline double sd_capsule(Vec2 p, Vec2 a, Vec2 b, double ra, double rb)
{
    const Vec2 e = b - a;
    const double h = clamp01(dot(p - a, e) / dot(e, e));
    return length(p - a - e * h) - mix(ra, rb, h);
}

// Simple polygon (exact; after Inigo Quilez's sdPolygon).
inline double sd_polygon(Vec2 p, std::span<const Vec2> v)
{
    double d = dot(p - v[0], p - v[0]);
    double sign = 1.0;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i, ++i) {
        const Vec2 e = v[j] - v[i], w = p - v[i];
        const Vec2 b = w - e * clamp01(dot(w, e) / dot(e, e));
        d = std::min(d, dot(b, b));
        const bool c1 = p.y >= v[i].y, c2 = p.y<v[j].y, c3 = e.x * w.y> e.y * w.x;
        if ((c1 && c2 && c3) || (!c1 && !c2 && !c3)) sign = -sign;
    }
    return sign * std::sqrt(d);
}

inline double smooth_union(double a, double b, double k)
{
    const double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
}

using Shape = std::function<double(Vec2)>;

}  // namespace celkit::sample
