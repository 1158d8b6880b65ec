// CPU reference of texture sampling (ops/texture_sample.hpp): mip chain construction, the level of
// detail from the coordinate map's finite differences, and Vulkan's repeat / bilinear / linear-mipmap
// filtering written out (Vulkan spec, "Texel Filtering" and "Wrapping Operation").
#include "celkit/ops/texture_sample.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace celkit::ops {

ImageF identity_coords(int width, int height)
{
    ImageF c(width, height, 2);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            c.at(x, y, 0) = static_cast<float>(x) + 0.5f;
            c.at(x, y, 1) = static_cast<float>(y) + 0.5f;
        }
    return c;
}

namespace {

float quantise(float v)
{
    return std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;
}

ImageF to_rgba(const ImageF& t)
{
    ImageF out(t.width(), t.height(), 4, 1.0f);
    const int c = t.channels();
    for (int k = 0; k < 4; ++k) {
        // grey -> r, g, b; grey + alpha -> r, g, b + a; RGB(A) as is; missing alpha stays 1
        int src = k;
        if (c <= 2)
            src = k < 3 ? 0 : (c == 2 ? 1 : -1);
        else if (k == 3 && c == 3)
            src = -1;
        if (src < 0) continue;
        const auto from = t.plane(src);
        const auto to = out.plane(k);
        std::transform(from.begin(), from.end(), to.begin(), [](float v) { return std::clamp(v, 0.0f, 1.0f); });
    }
    return out;
}

// Area-average weights of one axis n -> m = max(1, n / 2): output i covers [i n / m, (i + 1) n / m).
struct Taps {
    int first;
    std::vector<double> w;
};

std::vector<Taps> area_taps(int n, int m)
{
    std::vector<Taps> taps(static_cast<std::size_t>(m));
    const double r = static_cast<double>(n) / m;
    for (int i = 0; i < m; ++i) {
        const double a = i * r, b = (i + 1) * r;
        Taps& t = taps[static_cast<std::size_t>(i)];
        t.first = static_cast<int>(std::floor(a));
        for (int j = t.first; j < n && j < b; ++j)
            t.w.push_back((std::min<double>(j + 1, b) - std::max<double>(j, a)) / r);
    }
    return taps;
}

ImageF downsample(const ImageF& src)
{
    const int w = src.width(), h = src.height();
    const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    const std::vector<Taps> tx = area_taps(w, nw), ty = area_taps(h, nh);
    ImageF rows(nw, h, 4), out(nw, nh, 4);
    for (int c = 0; c < 4; ++c)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < nw; ++x) {
                const Taps& t = tx[static_cast<std::size_t>(x)];
                double acc = 0.0;
                for (std::size_t k = 0; k < t.w.size(); ++k)
                    acc += t.w[k] * src.at(t.first + static_cast<int>(k), y, c);
                rows.at(x, y, c) = static_cast<float>(acc);
            }
    for (int c = 0; c < 4; ++c)
        for (int y = 0; y < nh; ++y)
            for (int x = 0; x < nw; ++x) {
                const Taps& t = ty[static_cast<std::size_t>(y)];
                double acc = 0.0;
                for (std::size_t k = 0; k < t.w.size(); ++k)
                    acc += t.w[k] * rows.at(x, t.first + static_cast<int>(k), c);
                out.at(x, y, c) = static_cast<float>(acc);
            }
    return out;
}

ImageF quantised(ImageF img)
{
    for (float& v : img.data()) v = quantise(v);
    return img;
}

int wrap(int i, int n)
{
    return ((i % n) + n) % n;
}

// One bilinear sample of a level at normalised (s, t), repeat addressing.
std::array<float, 4> bilinear(const ImageF& level, float s, float t)
{
    // Non-finite coordinates have no defined texel; read the origin rather than convert NaN to int.
    if (!std::isfinite(s)) s = 0.0f;
    if (!std::isfinite(t)) t = 0.0f;
    const int w = level.width(), h = level.height();
    const float u = (s - std::floor(s)) * static_cast<float>(w) - 0.5f;
    const float v = (t - std::floor(t)) * static_cast<float>(h) - 0.5f;
    const float fu = std::floor(u), fv = std::floor(v);
    const float a = u - fu, b = v - fv;
    const int i0 = wrap(static_cast<int>(fu), w), i1 = wrap(static_cast<int>(fu) + 1, w);
    const int j0 = wrap(static_cast<int>(fv), h), j1 = wrap(static_cast<int>(fv) + 1, h);
    std::array<float, 4> out{};
    for (int c = 0; c < 4; ++c)
        out[static_cast<std::size_t>(c)] = (1 - b) * ((1 - a) * level.at(i0, j0, c) + a * level.at(i1, j0, c)) +
                                           b * ((1 - a) * level.at(i0, j1, c) + a * level.at(i1, j1, c));
    return out;
}

void check_inputs(const MipChain& texture, const ImageF& coords, const ImageI32& labels)
{
    if (texture.levels.empty()) throw InvalidArgument("texture sampling: empty mip chain");
    if (coords.channels() != 2) throw InvalidArgument("texture sampling: the coordinate map needs 2 channels");
    if (labels.channels() != 1 || labels.width() != coords.width() || labels.height() != coords.height())
        throw InvalidArgument("texture sampling: the label image must be 1 channel of the coordinate map's size");
}

}  // namespace

MipChain build_mip_chain(const ImageF& texture)
{
    if (texture.empty()) throw InvalidArgument("build_mip_chain: empty texture");
    MipChain chain;
    ImageF level = to_rgba(texture);
    chain.levels.push_back(quantised(level));
    while (level.width() > 1 || level.height() > 1) {
        level = downsample(level);
        chain.levels.push_back(quantised(level));
    }
    return chain;
}

Affine2 Affine2::placement(float scale, float rotation_degrees, std::array<float, 2> offset)
{
    if (!(scale > 0.0f) || !std::isfinite(scale))
        throw InvalidArgument("texture placement: scale must be positive (got " + std::to_string(scale) + ")");
    const float a = -rotation_degrees * std::numbers::pi_v<float> / 180.0f;
    const float c = std::cos(a) / scale, s = std::sin(a) / scale;
    // texel = R(a) (p - offset) / scale
    return {{c, -s, -(c * offset[0] - s * offset[1]), s, c, -(s * offset[0] + c * offset[1])}};
}

float texture_lod(const MipChain& texture, const ImageF& coords, const ImageI32& labels, const Affine2& map, int x,
                  int y)
{
    const int w = coords.width(), h = coords.height();
    const int label = labels.at(x, y);
    const float cx = coords.at(x, y, 0), cy = coords.at(x, y, 1);
    // One-sided difference toward a neighbour of the same label (forward preferred), else zero.
    auto diff = [&](int dx, int dy, float& ddx, float& ddy) {
        ddx = ddy = 0.0f;
        const int fx = x + dx, fy = y + dy, bx = x - dx, by = y - dy;
        if (fx < w && fy < h && labels.at(fx, fy) == label) {
            ddx = coords.at(fx, fy, 0) - cx;
            ddy = coords.at(fx, fy, 1) - cy;
        } else if (bx >= 0 && by >= 0 && labels.at(bx, by) == label) {
            ddx = cx - coords.at(bx, by, 0);
            ddy = cy - coords.at(bx, by, 1);
        }
    };
    const auto& m = map.m;
    float ax, ay, bx, by;
    diff(1, 0, ax, ay);
    diff(0, 1, bx, by);
    const float tx0 = m[0] * ax + m[1] * ay, ty0 = m[3] * ax + m[4] * ay;  // dT/dx
    const float tx1 = m[0] * bx + m[1] * by, ty1 = m[3] * bx + m[4] * by;  // dT/dy
    const float rho2 = std::max(tx0 * tx0 + ty0 * ty0, tx1 * tx1 + ty1 * ty1);
    const float lod = rho2 > 1.0f ? 0.5f * std::log2(rho2) : 0.0f;  // log2 rho, without log2(0)
    return std::min(lod, static_cast<float>(texture.level_count() - 1));
}

std::array<float, 4> sample_trilinear(const MipChain& texture, float tx, float ty, float lod)
{
    const float s = tx * (1.0f / static_cast<float>(texture.width()));
    const float t = ty * (1.0f / static_cast<float>(texture.height()));
    const int last = texture.level_count() - 1;
    lod = std::clamp(lod, 0.0f, static_cast<float>(last));
    const int lo = static_cast<int>(std::floor(lod));
    const int hi = std::min(lo + 1, last);
    const float f = lod - static_cast<float>(lo);
    const std::array<float, 4> a = bilinear(texture.levels[static_cast<std::size_t>(lo)], s, t);
    if (f == 0.0f) return a;
    const std::array<float, 4> b = bilinear(texture.levels[static_cast<std::size_t>(hi)], s, t);
    std::array<float, 4> out{};
    for (std::size_t c = 0; c < 4; ++c) out[c] = (1 - f) * a[c] + f * b[c];
    return out;
}

PixelRect label_bounds(const ImageI32& labels, int label)
{
    int x0 = labels.width(), y0 = labels.height(), x1 = -1, y1 = -1;
    for (int y = 0; y < labels.height(); ++y)
        for (int x = 0; x < labels.width(); ++x)
            if (labels.at(x, y) == label) {
                x0 = std::min(x0, x);
                x1 = std::max(x1, x);
                y0 = std::min(y0, y);
                y1 = std::max(y1, y);
            }
    if (x1 < 0) return {};
    return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

PixelRect PixelRect::clipped(int image_width, int image_height) const
{
    const int x0 = std::max(x, 0), y0 = std::max(y, 0);
    const int x1 = std::min(x + width, image_width), y1 = std::min(y + height, image_height);
    if (empty() || x1 <= x0 || y1 <= y0) return {};
    return {x0, y0, x1 - x0, y1 - y0};
}

void sample_texture_cpu(const MipChain& texture, const ImageF& coords, const ImageI32& labels, int label,
                        const Affine2& map, ImageF& rgba_out, std::optional<PixelRect> region)
{
    check_inputs(texture, coords, labels);
    const int w = coords.width(), h = coords.height();
    if (rgba_out.empty()) rgba_out = ImageF(w, h, 4);
    if (rgba_out.width() != w || rgba_out.height() != h || rgba_out.channels() != 4)
        throw InvalidArgument("texture sampling: the output must be 4 channels of the coordinate map's size");
    const PixelRect r = region.value_or(PixelRect{0, 0, w, h}).clipped(w, h);
    const auto& m = map.m;
    for (int y = r.y; y < r.y + r.height; ++y)
        for (int x = r.x; x < r.x + r.width; ++x) {
            if (labels.at(x, y) != label) continue;
            const float cx = coords.at(x, y, 0), cy = coords.at(x, y, 1);
            const float tx = m[0] * cx + m[1] * cy + m[2], ty = m[3] * cx + m[4] * cy + m[5];
            const std::array<float, 4> rgba =
                sample_trilinear(texture, tx, ty, texture_lod(texture, coords, labels, map, x, y));
            for (int c = 0; c < 4; ++c) rgba_out.at(x, y, c) = rgba[static_cast<std::size_t>(c)];
        }
}

}  // namespace celkit::ops
