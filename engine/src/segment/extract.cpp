// Fragment extraction (segment/extract.hpp): the two distance fields on the dense grid, the outline
// thickness from their medial axis, and the fragment's image and region map.
#include "celkit/segment/extract.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <optional>

#include "celkit/core/error.hpp"
#include "celkit/ops/distance.hpp"

namespace celkit::segment {

namespace {

// The distance fields are computed on a window around the selection: kWindowMargin input pixels beyond
// its bounding box on each side (clipped to the grid), and on the whole grid when the window cannot
// decide every pixel as the whole grid would (window_decides).
constexpr int kWindowMargin = 40;
constexpr float kSlack = 2.0f;  // dense pixels, for the discrete grid

struct Window {
    int x0, y0, x1, y1;  // in the dense grid
    int w, h;            // of the grid
    bool whole() const { return x0 == 0 && y0 == 0 && x1 == w && y1 == h; }
    // From window pixel (x, y) (window coordinates) to the nearest grid pixel outside the window (a
    // side on the grid's border has none beyond it).
    float inset(int x, int y) const
    {
        float e = INFINITY;
        if (x0 > 0) e = std::min(e, static_cast<float>(x + 1));
        if (x1 < w) e = std::min(e, static_cast<float>(x1 - x0 - x));
        if (y0 > 0) e = std::min(e, static_cast<float>(y + 1));
        if (y1 < h) e = std::min(e, static_cast<float>(y1 - y0 - y));
        return e;
    }
};

// Steps 1-3 of segment/extract.hpp on `win`; nullopt where the window does not decide as the whole grid
// would. In the window D_sel is exact (every selected pixel lies inside it); D_rest is exact wherever it
// is below the distance to the window's edge. Only outline pixels with D_sel <= D_rest + 1 use D_rest
// (closer to the selection, or medial), so the window decides when each of them has D_rest + slack
// within its distance to the edge: then their values are exact, their medial disks stay inside, and no
// pixel outside is closer to the selection than to the rest (the straight path from such a pixel to
// the selection would cross the edge at an outline pixel with D_rest beyond its distance to the edge).
// The median thickness step reaches D_sel <= median, inside the window when median + slack <= the margin.
std::optional<Fragment> extract_in(const Segmentation& s, const std::vector<std::uint8_t>& selected, const Window& win,
                                   int margin, const ops::Exec& exec)
{
    const ImageI32& labels = s.dense_labels;
    const int ww = win.x1 - win.x0, wh = win.y1 - win.y0;
    auto label_at = [&](int x, int y) { return labels.at(x + win.x0, y + win.y0); };
    ImageU8 sel(ww, wh, 1), rest(ww, wh, 1);
    for (int y = 0; y < wh; ++y)
        for (int x = 0; x < ww; ++x) {
            const std::int32_t l = label_at(x, y);
            sel.at(x, y) = l > 0 && selected[l];
            rest.at(x, y) = l > 0 && !selected[l];
        }
    ops::DistanceParams dp;
    dp.nearest = false;
    dp.allow_empty = true;  // every region selected: no "rest"
    // The two fields are independent: on the CPU the second runs on another thread (the viewer's
    // selection outline waits for both).
    const auto field = [&](const ImageU8& mask) { return ops::distance_transform(mask, dp, exec).distance; };
    ImageF d_sel, d_rest;
    if (exec.backend == ops::Backend::cpu) {
        std::future<ImageF> other = std::async(std::launch::async, field, std::cref(rest));
        d_sel = field(sel);
        d_rest = other.get();
    } else {
        d_sel = field(sel);
        d_rest = field(rest);
    }

    // Steps 1 and 2: the closer outline pixels, and the medial axis.
    ImageU8 mask(ww, wh, 1);
    std::vector<int> medial;
    std::vector<float> thickness;
    for (int y = 0; y < wh; ++y)
        for (int x = 0; x < ww; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * ww + x;
            if (label_at(x, y) != 0) {
                mask.data()[p] = sel.data()[p];
                continue;
            }
            const float a = d_sel.data()[p], b = d_rest.data()[p];
            if (!win.whole() && a <= b + 1.0f && !(b + kSlack <= win.inset(x, y))) return std::nullopt;
            if (a < b) mask.data()[p] = 1;
            if (std::isfinite(b) && std::abs(a - b) <= 1.0f) {
                medial.push_back(static_cast<int>(p));
                thickness.push_back(a + b);
            }
        }
    // Step 3: the whole outline across its local thickness. A medial pixel at distance b from the rest
    // lies mid-line; the disk of radius b around it holds no other region's pixel and reaches both
    // edges of the line there, however thick the line is at that point.
    for (const int m : medial) {
        const float r = d_rest.data()[static_cast<std::size_t>(m)];
        const int ri = static_cast<int>(r), mx = m % ww, my = m / ww;
        for (int y = std::max(my - ri, 0); y <= std::min(my + ri, wh - 1); ++y) {
            const float dy = static_cast<float>(y - my);
            const int span = static_cast<int>(std::sqrt(std::max(r * r - dy * dy, 0.0f)));
            for (int x = std::max(mx - span, 0); x <= std::min(mx + span, ww - 1); ++x)
                if (label_at(x, y) == 0) mask.at(x, y) = 1;
        }
    }
    Fragment f;
    // And, where no medial pixel reaches (a junction's blob of ink, a line whose far side is outline
    // again), the outline within the median thickness of the selection.
    if (!thickness.empty()) {
        const auto mid = thickness.begin() + static_cast<std::ptrdiff_t>(thickness.size() / 2);
        std::nth_element(thickness.begin(), mid, thickness.end());
        if (!win.whole() && !(*mid + kSlack <= static_cast<float>(margin))) return std::nullopt;
        f.outline_thickness = *mid / static_cast<float>(s.supersample);
        f.medial_pixels = static_cast<int>(medial.size());
        for (int y = 0; y < wh; ++y)
            for (int x = 0; x < ww; ++x)
                if (label_at(x, y) == 0 && d_sel.at(x, y) <= *mid) mask.at(x, y) = 1;
    }
    f.dense_mask = ImageU8(win.w, win.h, 1);
    for (int y = 0; y < wh; ++y)
        for (int x = 0; x < ww; ++x) f.dense_mask.at(x + win.x0, y + win.y0) = mask.at(x, y);
    return f;
}

}  // namespace

Fragment extract_fragment(const Segmentation& s, const std::vector<int>& regions, const ops::Exec& exec)
{
    const ImageI32& labels = s.dense_labels;
    if (labels.empty()) throw InvalidArgument("extract_fragment: empty segmentation");
    const int count = static_cast<int>(s.regions.size());
    std::vector<std::uint8_t> selected(static_cast<std::size_t>(count) + 1, 0);
    for (const int id : regions) {
        if (id < 1 || id > count)
            throw InvalidArgument("extract_fragment: region id " + std::to_string(id) + " is not in 1.." +
                                  std::to_string(count));
        selected[id] = 1;
    }
    std::vector<int> ids;
    for (int id = 1; id <= count; ++id)
        if (selected[id]) ids.push_back(id);
    if (ids.empty()) throw InvalidArgument("extract_fragment: no region selected");

    const int w = labels.width(), h = labels.height();
    int bx0 = w, by0 = h, bx1 = 0, by1 = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (const std::int32_t l = labels.at(x, y); l > 0 && selected[l])
                bx0 = std::min(bx0, x), by0 = std::min(by0, y), bx1 = std::max(bx1, x + 1), by1 = std::max(by1, y + 1);
    const int margin = kWindowMargin * s.supersample;
    const Window window{std::max(bx0 - margin, 0), std::max(by0 - margin, 0), std::min(bx1 + margin, w),
                        std::min(by1 + margin, h), w, h};
    std::optional<Fragment> f = extract_in(s, selected, window, margin, exec);
    if (!f) f = extract_in(s, selected, Window{0, 0, w, h, w, h}, margin, exec);
    f->regions = std::move(ids);
    return std::move(*f);
}

namespace {

void check_scale(const Segmentation& s, const Fragment& f, int scale)
{
    if (scale != 1 && scale != s.supersample)
        throw InvalidArgument("fragment scale must be 1 or " + std::to_string(s.supersample) + " (got " +
                              std::to_string(scale) + ")");
    if (f.dense_mask.width() != s.dense_labels.width() || f.dense_mask.height() != s.dense_labels.height())
        throw InvalidArgument("fragment does not belong to this segmentation (sizes differ)");
}

// RGB over white paper of a 1-4 channel image (grey, grey + alpha, RGB, RGBA), as the segmentation sees it.
ImageF rgb_over_white(const ImageF& image)
{
    const int w = image.width(), h = image.height(), c = image.channels();
    if (c < 1 || c > 4) throw InvalidArgument("fragment image: expected 1-4 channels, got " + std::to_string(c));
    ImageF out(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float alpha = (c == 2 || c == 4) ? std::clamp(image.at(x, y, c - 1), 0.0f, 1.0f) : 1.0f;
            for (int k = 0; k < 3; ++k) {
                const float v = image.at(x, y, c >= 3 ? k : 0);
                out.at(x, y, k) = v * alpha + (1.0f - alpha);
            }
        }
    return out;
}

}  // namespace

ImageF fragment_image(const ImageF& image, const Segmentation& s, const Fragment& f, int scale)
{
    check_scale(s, f, scale);
    if (image.width() != s.labels.width() || image.height() != s.labels.height())
        throw InvalidArgument("fragment image: the image is " + std::to_string(image.width()) + "x" +
                              std::to_string(image.height()) + ", the segmentation " + std::to_string(s.labels.width()) +
                              "x" + std::to_string(s.labels.height()));
    const int ss = s.supersample;
    const int w = image.width(), h = image.height();
    if (scale != 1) return dense_fragment_crop(image, s, f, 0, 0, w, h);
    const ImageF rgb = rgb_over_white(image);
    {
        ImageF out(w, h, 4);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                int in = 0;
                for (int dy = 0; dy < ss; ++dy)
                    for (int dx = 0; dx < ss; ++dx) in += f.dense_mask.at(x * ss + dx, y * ss + dy);
                if (in == 0) continue;  // transparent black
                for (int k = 0; k < 3; ++k) out.at(x, y, k) = rgb.at(x, y, k);
                out.at(x, y, 3) = static_cast<float>(in) / static_cast<float>(ss * ss);
            }
        return out;
    }
}

ImageF dense_fragment_crop(const ImageF& image, const Segmentation& s, const Fragment& f, int bx0, int by0, int bx1, int by1)
{
    check_scale(s, f, s.supersample);
    const int w = image.width(), h = image.height();
    if (w != s.labels.width() || h != s.labels.height() || bx0 < 0 || by0 < 0 || bx1 > w || by1 > h || bx0 >= bx1 || by0 >= by1)
        throw InvalidArgument("dense_fragment_crop: the box or the image does not fit the segmentation");
    const ImageF rgb = rgb_over_white(image);
    const int ss = s.supersample;
    // Bilinear: dense pixel centre (X + 0.5) / ss - 0.5 in input pixel-centre coordinates, clamped at the
    // border (as the 4x LoG's upsampling).
    const int ox = bx0 * ss, oy = by0 * ss;
    ImageF out((bx1 - bx0) * ss, (by1 - by0) * ss, 4);
    for (int y = oy; y < by1 * ss; ++y) {
        const float fy = std::clamp((static_cast<float>(y) + 0.5f) / float(ss) - 0.5f, 0.0f, float(h - 1));
        const int y0 = std::min(static_cast<int>(fy), h - 1), y1 = std::min(y0 + 1, h - 1);
        const float ty = fy - static_cast<float>(y0);
        for (int x = ox; x < bx1 * ss; ++x) {
            if (!f.dense_mask.at(x, y)) continue;
            const float fx = std::clamp((static_cast<float>(x) + 0.5f) / float(ss) - 0.5f, 0.0f, float(w - 1));
            const int x0 = std::min(static_cast<int>(fx), w - 1), x1 = std::min(x0 + 1, w - 1);
            const float tx = fx - static_cast<float>(x0);
            for (int k = 0; k < 3; ++k) {
                const float top = rgb.at(x0, y0, k) * (1 - tx) + rgb.at(x1, y0, k) * tx;
                const float bottom = rgb.at(x0, y1, k) * (1 - tx) + rgb.at(x1, y1, k) * tx;
                out.at(x - ox, y - oy, k) = top * (1 - ty) + bottom * ty;
            }
            out.at(x - ox, y - oy, 3) = 1.0f;
        }
    }
    return out;
}

ImageI32 fragment_regions(const Segmentation& s, const Fragment& f, int scale)
{
    check_scale(s, f, scale);
    const ImageI32& dense = s.dense_labels;
    auto id_of = [&](int x, int y) {
        const std::int32_t l = dense.at(x, y);
        return l == 0 ? fragment_outline_id : l;
    };
    if (scale == s.supersample) {
        ImageI32 out(dense.width(), dense.height(), 1);
        for (int y = 0; y < dense.height(); ++y)
            for (int x = 0; x < dense.width(); ++x)
                if (f.dense_mask.at(x, y)) out.at(x, y) = id_of(x, y);
        return out;
    }
    const int ss = s.supersample, w = s.labels.width(), h = s.labels.height();
    ImageI32 out(w, h, 1);
    std::vector<std::pair<int, int>> votes;  // (id, count), at most ss^2 entries
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            votes.clear();
            int in = 0;
            for (int dy = 0; dy < ss; ++dy)
                for (int dx = 0; dx < ss; ++dx) {
                    if (!f.dense_mask.at(x * ss + dx, y * ss + dy)) continue;
                    ++in;
                    const int id = id_of(x * ss + dx, y * ss + dy);
                    auto it = std::find_if(votes.begin(), votes.end(), [id](const auto& v) { return v.first == id; });
                    if (it == votes.end())
                        votes.push_back({id, 1});
                    else
                        ++it->second;
                }
            if (2 * in < ss * ss) continue;
            // Most frequent; ties to the smaller id (region over outline).
            std::pair<int, int> best{0, 0};
            for (const auto& v : votes)
                if (v.second > best.second || (v.second == best.second && v.first < best.first)) best = v;
            out.at(x, y) = best.first;
        }
    return out;
}

}  // namespace celkit::segment
