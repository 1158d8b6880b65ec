// Beier-Neely metamorphosis and affine maps over a canvas (ops/morph.hpp): the checks, the map and the
// CPU reference. Written in the order of shaders/morph_over.comp so both round alike.
#include <algorithm>
#include <cmath>
#include <utility>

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

Point2 inverse_map(const InverseWarp& warp, const MorphParams& params, Point2 x)
{
    if (!warp.lines) {
        const auto& m = warp.affine;
        return {m[0] * x[0] + m[1] * x[1] + m[2], m[3] * x[0] + m[4] * x[1] + m[5]};
    }
    float sx = 0.0f, sy = 0.0f, wsum = 0.0f;
    for (const FeatureLinePair& l : warp.pairs) {
        const float dx = l.target_q[0] - l.target_p[0], dy = l.target_q[1] - l.target_p[1];
        const float len2 = dx * dx + dy * dy, len = std::sqrt(len2);
        const float rx = x[0] - l.target_p[0], ry = x[1] - l.target_p[1];
        const float u = (rx * dx + ry * dy) / len2;
        const float v = (rx * -dy + ry * dx) / len;
        const float ex = l.source_q[0] - l.source_p[0], ey = l.source_q[1] - l.source_p[1];
        const float elen = std::sqrt(ex * ex + ey * ey);
        const float sv = warp.perpendicular_scale * v / elen;
        const float xi = l.source_p[0] + u * ex - sv * ey, yi = l.source_p[1] + u * ey + sv * ex;
        float dist;
        if (u < 0.0f)
            dist = std::sqrt(rx * rx + ry * ry);
        else if (u > 1.0f)
            dist = std::hypot(x[0] - l.target_q[0], x[1] - l.target_q[1]);
        else
            dist = std::abs(v);
        const float w = std::pow(std::pow(len, params.p) / (params.a + dist), params.b);
        sx += w * (xi - x[0]);
        sy += w * (yi - x[1]);
        wsum += w;
    }
    return {x[0] + sx / wsum, x[1] + sy / wsum};
}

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
    Point2 x = guess;
    for (int iteration = 0; iteration < 12; ++iteration) {
        const Point2 f = inverse_map(warp, params, x);
        const float rx = f[0] - source[0], ry = f[1] - source[1];
        if (std::hypot(rx, ry) < 1e-3f) return x;
        const float h = 0.01f;
        const Point2 fx0 = inverse_map(warp, params, {x[0] - h, x[1]}), fx1 = inverse_map(warp, params, {x[0] + h, x[1]});
        const Point2 fy0 = inverse_map(warp, params, {x[0], x[1] - h}), fy1 = inverse_map(warp, params, {x[0], x[1] + h});
        const double a = (fx1[0] - fx0[0]) / (2 * h), c = (fx1[1] - fx0[1]) / (2 * h);
        const double b = (fy1[0] - fy0[0]) / (2 * h), d = (fy1[1] - fy0[1]) / (2 * h);
        const double det = a * d - b * c;
        if (!(std::abs(det) > 1e-6)) return guess;
        x = {static_cast<float>(x[0] - (d * rx - b * ry) / det), static_cast<float>(x[1] - (-c * rx + a * ry) / det)};
    }
    const Point2 f = inverse_map(warp, params, x);
    return std::hypot(f[0] - source[0], f[1] - source[1]) < 0.05f ? x : guess;
}

void morph_over_cpu(const ImageF& source, float source_scale, const InverseWarp& warp, const MorphParams& params,
                    ImageF& canvas)
{
    check_morph(source.channels(), canvas.channels(), source_scale, warp, params);
    const int sw = source.width(), sh = source.height(), n = params.supersample;
    const float inv_n = 1.0f / static_cast<float>(n), inv_count = 1.0f / static_cast<float>(n * n);
    auto texel = [&](int x, int y, int c) {
        return x >= 0 && y >= 0 && x < sw && y < sh ? source.at(x, y, c) : 0.0f;
    };
    for (int y = 0; y < canvas.height(); ++y)
        for (int x = 0; x < canvas.width(); ++x) {
            float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const Point2 X{static_cast<float>(x) + (static_cast<float>(i) + 0.5f) * inv_n,
                                   static_cast<float>(y) + (static_cast<float>(j) + 0.5f) * inv_n};
                    const Point2 s = inverse_map(warp, params, X);
                    // Bilinear at pixel centres of the source grid.
                    const float tx = s[0] * source_scale - 0.5f, ty = s[1] * source_scale - 0.5f;
                    if (!(tx > -1.0f && ty > -1.0f && tx < static_cast<float>(sw) && ty < static_cast<float>(sh)))
                        continue;
                    const float fx = std::floor(tx), fy = std::floor(ty);
                    const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
                    const float ax = tx - fx, ay = ty - fy;
                    for (int c = 0; c < 4; ++c) {
                        const float top = texel(x0, y0, c) * (1.0f - ax) + texel(x0 + 1, y0, c) * ax;
                        const float bottom = texel(x0, y0 + 1, c) * (1.0f - ax) + texel(x0 + 1, y0 + 1, c) * ax;
                        acc[c] += top * (1.0f - ay) + bottom * ay;
                    }
                }
            const float alpha = acc[3] * inv_count;
            for (int c = 0; c < 4; ++c) canvas.at(x, y, c) = acc[c] * inv_count + (1.0f - alpha) * canvas.at(x, y, c);
        }
}

}  // namespace celkit::ops
