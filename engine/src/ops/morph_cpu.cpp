// Beier-Neely metamorphosis and affine maps over a canvas (ops/morph.hpp): the checks, the map and the
// CPU reference. Written in the order of shaders/morph_over.comp so both round alike.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "celkit/core/error.hpp"
#include "celkit/ops/morph.hpp"

namespace celkit::ops {

void check_morph(int source_channels, int canvas_channels, float source_scale, const InverseWarp& warp,
                 const MorphParams& params)
{
    if (source_channels != 4 || canvas_channels != 4)
        throw InvalidArgument("morph: source and canvas must be premultiplied RGBA (4 channels)");
    if (!(source_scale > 0.0f) || !std::isfinite(source_scale)) throw InvalidArgument("morph: source_scale must be > 0");
    if (!(params.a > 0.0f) || !(params.b >= 0.5f && params.b <= 2.0f) || !(params.p >= 0.0f && params.p <= 1.0f))
        throw InvalidArgument("morph: need a > 0, b in [0.5, 2] and p in [0, 1]");
    if (params.supersample < 1 || params.supersample > 8) throw InvalidArgument("morph: supersample must be 1-8");
    for (const float m : warp.affine)
        if (!std::isfinite(m)) throw InvalidArgument("morph: the affine map must be finite");
    if (!warp.lines) return;
    if (warp.pairs.empty()) throw InvalidArgument("morph: no feature lines");
    if (!(warp.perpendicular_scale > 0.0f) || !std::isfinite(warp.perpendicular_scale))
        throw InvalidArgument("morph: perpendicular_scale must be > 0");
    for (const FeatureLinePair& l : warp.pairs) {
        const float ls = std::hypot(l.source_q[0] - l.source_p[0], l.source_q[1] - l.source_p[1]);
        const float lt = std::hypot(l.target_q[0] - l.target_p[0], l.target_q[1] - l.target_p[1]);
        if (!(ls > 1e-6f) || !(lt > 1e-6f) || !std::isfinite(ls) || !std::isfinite(lt))
            throw InvalidArgument("morph: a feature line has zero length");
    }
}

namespace {

// A line pair with what the map needs of it computed once (the same operations as per sample before,
// so the values are the same bits).
struct PreparedLine {
    float tpx, tpy, tqx, tqy;  // P', Q'
    float dx, dy, len2, len;   // Q' - P'
    float spx, spy, ex, ey, elen;  // P, Q - P
    float weight_num;          // |Q' - P'|^p
};

struct PreparedWarp {
    const InverseWarp& warp;
    float a, b;
    std::vector<PreparedLine> lines;
};

PreparedWarp prepare(const InverseWarp& warp, const MorphParams& params)
{
    PreparedWarp w{warp, params.a, params.b, {}};
    if (!warp.lines) return w;
    w.lines.reserve(warp.pairs.size());
    for (const FeatureLinePair& l : warp.pairs) {
        PreparedLine q{};
        q.tpx = l.target_p[0], q.tpy = l.target_p[1], q.tqx = l.target_q[0], q.tqy = l.target_q[1];
        q.dx = l.target_q[0] - l.target_p[0], q.dy = l.target_q[1] - l.target_p[1];
        q.len2 = q.dx * q.dx + q.dy * q.dy, q.len = std::sqrt(q.len2);
        q.spx = l.source_p[0], q.spy = l.source_p[1];
        q.ex = l.source_q[0] - l.source_p[0], q.ey = l.source_q[1] - l.source_p[1];
        q.elen = std::sqrt(q.ex * q.ex + q.ey * q.ey);
        q.weight_num = std::pow(q.len, params.p);
        w.lines.push_back(q);
    }
    return w;
}

// (|Q' - P'|^p / (a + dist))^b; b = 2 (the default) and 1 without pow.
inline float line_weight(const PreparedWarp& w, float num, float dist)
{
    const float q = num / (w.a + dist);
    if (w.b == 2.0f) return q * q;
    if (w.b == 1.0f) return q;
    return std::pow(q, w.b);
}

// The point X_i line l maps x to (before the weighted average): affine in x.
inline Point2 line_point(const PreparedLine& l, float perpendicular_scale, float x, float y, float* u_out = nullptr,
                         float* v_out = nullptr)
{
    const float rx = x - l.tpx, ry = y - l.tpy;
    const float u = (rx * l.dx + ry * l.dy) / l.len2;
    const float v = (rx * -l.dy + ry * l.dx) / l.len;
    const float sv = perpendicular_scale * v / l.elen;
    if (u_out) *u_out = u, *v_out = v;
    return {l.spx + u * l.ex - sv * l.ey, l.spy + u * l.ey + sv * l.ex};
}

Point2 map(const PreparedWarp& w, Point2 x)
{
    if (!w.warp.lines) {
        const auto& m = w.warp.affine;
        return {m[0] * x[0] + m[1] * x[1] + m[2], m[3] * x[0] + m[4] * x[1] + m[5]};
    }
    float sx = 0.0f, sy = 0.0f, wsum = 0.0f;
    for (const PreparedLine& l : w.lines) {
        float u = 0.0f, v = 0.0f;
        const Point2 xi = line_point(l, w.warp.perpendicular_scale, x[0], x[1], &u, &v);
        const float rx = x[0] - l.tpx, ry = x[1] - l.tpy;
        float dist;
        if (u < 0.0f)
            dist = std::sqrt(rx * rx + ry * ry);
        else if (u > 1.0f)
            dist = std::hypot(x[0] - l.tqx, x[1] - l.tqy);
        else
            dist = std::abs(v);
        const float wt = line_weight(w, l.weight_num, dist);
        sx += wt * (xi[0] - x[0]);
        sy += wt * (xi[1] - x[1]);
        wsum += wt;
    }
    return {x[0] + sx / wsum, x[1] + sy / wsum};
}

// Whether any point of the canvas box [x0, x1] x [y0, y1] can map into the source box [lo, hi]^2 (source
// units). The map is a convex combination of the lines' points X_i (positive weights), each affine in
// x, so it lies in the bounding box of the X_i images of the box's corners; the affine map is itself
// affine. `margin` covers the rounding of the weighted average.
bool may_reach(const PreparedWarp& w, float x0, float y0, float x1, float y1, const std::array<float, 4>& source_box)
{
    float lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
    auto add = [&](Point2 p) {
        lo_x = std::min(lo_x, p[0]), hi_x = std::max(hi_x, p[0]);
        lo_y = std::min(lo_y, p[1]), hi_y = std::max(hi_y, p[1]);
    };
    const float cx[2] = {x0, x1}, cy[2] = {y0, y1};
    for (const float y : cy)
        for (const float x : cx) {
            if (!w.warp.lines)
                add(map(w, {x, y}));
            else
                for (const PreparedLine& l : w.lines) add(line_point(l, w.warp.perpendicular_scale, x, y));
        }
    if (!(std::isfinite(lo_x) && std::isfinite(lo_y) && std::isfinite(hi_x) && std::isfinite(hi_y))) return true;
    const float margin = 1.0f + 1e-3f * std::max({std::abs(lo_x), std::abs(hi_x), std::abs(lo_y), std::abs(hi_y)});
    return hi_x + margin >= source_box[0] && lo_x - margin <= source_box[2] && hi_y + margin >= source_box[1] &&
           lo_y - margin <= source_box[3];
}

}  // namespace

Point2 inverse_map(const InverseWarp& warp, const MorphParams& params, Point2 x) { return map(prepare(warp, params), x); }

Point2 forward_map(const InverseWarp& warp, const MorphParams& params, Point2 source)
{
    if (!warp.lines) {
        const auto& m = warp.affine;
        const double det = double(m[0]) * m[4] - double(m[1]) * m[3];
        if (std::abs(det) < 1e-12) throw InvalidArgument("morph: the affine map is singular");
        const double dx = source[0] - m[2], dy = source[1] - m[5];
        return {static_cast<float>((m[4] * dx - m[1] * dy) / det), static_cast<float>((-m[3] * dx + m[0] * dy) / det)};
    }
    InverseWarp swapped = warp;
    for (FeatureLinePair& l : swapped.pairs) {
        std::swap(l.source_p, l.target_p);
        std::swap(l.source_q, l.target_q);
    }
    swapped.perpendicular_scale = 1.0f / warp.perpendicular_scale;
    const Point2 guess = inverse_map(swapped, params, source);
    const PreparedWarp prepared = prepare(warp, params);
    Point2 x = guess;
    for (int iteration = 0; iteration < 12; ++iteration) {
        const Point2 f = map(prepared, x);
        const float rx = f[0] - source[0], ry = f[1] - source[1];
        if (std::hypot(rx, ry) < 1e-3f) return x;
        const float h = 0.01f;
        const Point2 fx0 = map(prepared, {x[0] - h, x[1]}), fx1 = map(prepared, {x[0] + h, x[1]});
        const Point2 fy0 = map(prepared, {x[0], x[1] - h}), fy1 = map(prepared, {x[0], x[1] + h});
        const double a = (fx1[0] - fx0[0]) / (2 * h), c = (fx1[1] - fx0[1]) / (2 * h);
        const double b = (fy1[0] - fy0[0]) / (2 * h), d = (fy1[1] - fy0[1]) / (2 * h);
        const double det = a * d - b * c;
        if (!(std::abs(det) > 1e-6)) return guess;
        x = {static_cast<float>(x[0] - (d * rx - b * ry) / det), static_cast<float>(x[1] - (-c * rx + a * ry) / det)};
    }
    const Point2 f = map(prepared, x);
    return std::hypot(f[0] - source[0], f[1] - source[1]) < 0.05f ? x : guess;
}

void morph_over_cpu(const ImageF& source, float source_scale, const InverseWarp& warp, const MorphParams& params,
                    ImageF& canvas)
{
    check_morph(source.channels(), canvas.channels(), source_scale, warp, params);
    const PreparedWarp prepared = prepare(warp, params);
    const int sw = source.width(), sh = source.height(), n = params.supersample;
    const float inv_n = 1.0f / static_cast<float>(n), inv_count = 1.0f / static_cast<float>(n * n);
    auto texel = [&](int x, int y, int c) {
        return x >= 0 && y >= 0 && x < sw && y < sh ? source.at(x, y, c) : 0.0f;
    };
    const float* plane[4];
    for (int c = 0; c < 4; ++c) plane[c] = &source.at(0, 0, c);
    // Where a sample reads anything (tx in (-1, sw), ty in (-1, sh) below), in source units.
    const std::array<float, 4> source_box{-0.5f / source_scale, -0.5f / source_scale,
                                          (static_cast<float>(sw) + 0.5f) / source_scale,
                                          (static_cast<float>(sh) + 0.5f) / source_scale};
    // Tiles no sample of which can reach the source are left as they are: their samples would all be
    // transparent, and canvas = 0 + (1 - 0) canvas leaves the canvas's bits unchanged.
    constexpr int kTile = 8;
    for (int ty0 = 0; ty0 < canvas.height(); ty0 += kTile)
        for (int tx0 = 0; tx0 < canvas.width(); tx0 += kTile) {
            const int tx1 = std::min(tx0 + kTile, canvas.width()), ty1 = std::min(ty0 + kTile, canvas.height());
            if (!may_reach(prepared, static_cast<float>(tx0), static_cast<float>(ty0), static_cast<float>(tx1),
                           static_cast<float>(ty1), source_box))
                continue;
            for (int y = ty0; y < ty1; ++y)
                for (int x = tx0; x < tx1; ++x) {
                    float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
                    for (int j = 0; j < n; ++j)
                        for (int i = 0; i < n; ++i) {
                            const Point2 X{static_cast<float>(x) + (static_cast<float>(i) + 0.5f) * inv_n,
                                           static_cast<float>(y) + (static_cast<float>(j) + 0.5f) * inv_n};
                            const Point2 s = map(prepared, X);
                            // Bilinear at pixel centres of the source grid.
                            const float tx = s[0] * source_scale - 0.5f, ty = s[1] * source_scale - 0.5f;
                            if (!(tx > -1.0f && ty > -1.0f && tx < static_cast<float>(sw) && ty < static_cast<float>(sh)))
                                continue;
                            const float fx = std::floor(tx), fy = std::floor(ty);
                            const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
                            const float ax = tx - fx, ay = ty - fy;
                            if (x0 >= 0 && y0 >= 0 && x0 + 1 < sw && y0 + 1 < sh) {  // all four texels inside
                                const std::size_t o = static_cast<std::size_t>(y0) * static_cast<std::size_t>(sw) +
                                                      static_cast<std::size_t>(x0);
                                for (int c = 0; c < 4; ++c) {
                                    const float* t = plane[c] + o;
                                    const float top = t[0] * (1.0f - ax) + t[1] * ax;
                                    const float bottom = t[sw] * (1.0f - ax) + t[sw + 1] * ax;
                                    acc[c] += top * (1.0f - ay) + bottom * ay;
                                }
                                continue;
                            }
                            for (int c = 0; c < 4; ++c) {
                                const float top = texel(x0, y0, c) * (1.0f - ax) + texel(x0 + 1, y0, c) * ax;
                                const float bottom = texel(x0, y0 + 1, c) * (1.0f - ax) + texel(x0 + 1, y0 + 1, c) * ax;
                                acc[c] += top * (1.0f - ay) + bottom * ay;
                            }
                        }
                    const float alpha = acc[3] * inv_count;
                    for (int c = 0; c < 4; ++c)
                        canvas.at(x, y, c) = acc[c] * inv_count + (1.0f - alpha) * canvas.at(x, y, c);
                }
        }
}

}  // namespace celkit::ops
