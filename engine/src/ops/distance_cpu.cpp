// Distance transforms on the CPU (ops/distance.hpp): the exact Euclidean transform of Felzenszwalb &
// Huttenlocher 2012 ("Distance transforms of sampled functions", section 2.1 and algorithm 1 of the 1D
// lower envelope of parabolas), separable: a column pass gives each pixel the nearest feature row in
// its column, then per row the lower envelope of the parabolas (p - q)^2 + g(q)^2 picks the column.
// Squared distances are integers held in doubles (exact far beyond (2 * 16384)^2). The Borgefors 5-7-11
// chamfer transform (Borgefors 1986, "Distance transformations in digital images", 5x5 mask) is two
// raster scans; the nearest feature travels with the chamfer values. Also the feature-set helpers, the
// method names and the backend dispatch.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "celkit/core/image_io.hpp"
#include "celkit/ops/distance.hpp"

namespace celkit::ops {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

std::string number_text(float v)
{
    if (std::isnan(v)) return "nan";
    std::string s = std::to_string(v);  // "%f": trim the trailing zeros
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
}

void check_features(const ImageU8& features)
{
    if (features.empty()) throw InvalidArgument("distance: features image is empty");
    if (features.channels() != 1)
        throw InvalidArgument("distance: features must have 1 channel (got " + std::to_string(features.channels()) +
                              ")");
}

// Per pixel (row-major, index y * w + x): the squared distance to the nearest site and its coordinates.
struct SiteDistances {
    std::vector<double> squared;
    std::vector<std::int32_t> nearest_x, nearest_y;
};

// Exact squared EDT of the sites {p : (features(p) != 0) == site_value}; at least one site exists.
SiteDistances exact_edt(const ImageU8& features, bool site_value, bool with_nearest)
{
    const int w = features.width(), h = features.height();
    const auto f = features.plane(0);
    const auto at = [w](int x, int y) {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    };
    const auto is_site = [&](int x, int y) { return (f[at(x, y)] != 0) == site_value; };

    // Column pass, row by row for locality: nearest site row above (forward) and below (backward).
    std::vector<std::int32_t> row_of(f.size(), -1);
    std::vector<std::int32_t> last(static_cast<std::size_t>(w), -1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (is_site(x, y)) last[static_cast<std::size_t>(x)] = y;
            row_of[at(x, y)] = last[static_cast<std::size_t>(x)];
        }
    std::fill(last.begin(), last.end(), -1);
    for (int y = h - 1; y >= 0; --y)
        for (int x = 0; x < w; ++x) {
            if (is_site(x, y)) last[static_cast<std::size_t>(x)] = y;
            const std::int32_t below = last[static_cast<std::size_t>(x)], above = row_of[at(x, y)];
            if (below >= 0 && (above < 0 || below - y < y - above)) row_of[at(x, y)] = below;
        }

    SiteDistances out;
    out.squared.assign(f.size(), inf);
    if (with_nearest) {
        out.nearest_x.assign(f.size(), -1);
        out.nearest_y.assign(f.size(), -1);
    }
    // Row pass: lower envelope of parabolas rooted at the columns with a site (g finite).
    std::vector<double> g(static_cast<std::size_t>(w)), z(static_cast<std::size_t>(w) + 1);
    std::vector<int> v(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        int k = -1;
        for (int q = 0; q < w; ++q) {
            const std::int32_t r = row_of[at(q, y)];
            const auto qs = static_cast<std::size_t>(q);
            g[qs] = r < 0 ? inf : static_cast<double>(y - r) * static_cast<double>(y - r);
            if (r < 0) continue;
            const double fq = g[qs] + static_cast<double>(q) * q;
            if (k < 0) {
                k = 0;
                v[0] = q;
                z[0] = -inf;
                z[1] = inf;
                continue;
            }
            // Where parabola q overtakes the envelope's last parabola; pop those it hides entirely.
            double s = 0.0;
            for (;;) {
                const int vk = v[static_cast<std::size_t>(k)];
                s = (fq - (g[static_cast<std::size_t>(vk)] + static_cast<double>(vk) * vk)) / (2.0 * (q - vk));
                if (s > z[static_cast<std::size_t>(k)]) break;
                --k;  // z[0] = -inf: never below 0
            }
            ++k;
            v[static_cast<std::size_t>(k)] = q;
            z[static_cast<std::size_t>(k)] = s;
            z[static_cast<std::size_t>(k) + 1] = inf;
        }
        if (k < 0) continue;  // no site in any column (not reached: callers ensure a site exists)
        k = 0;
        for (int p = 0; p < w; ++p) {
            while (z[static_cast<std::size_t>(k) + 1] < p) ++k;
            const int vk = v[static_cast<std::size_t>(k)];
            const std::size_t i = at(p, y);
            out.squared[i] = static_cast<double>(p - vk) * (p - vk) + g[static_cast<std::size_t>(vk)];
            if (with_nearest) {
                out.nearest_x[i] = vk;
                out.nearest_y[i] = row_of[at(vk, y)];
            }
        }
    }
    return out;
}

// 5-7-11 chamfer distances (units of 1/5 pixel) to the sites, by a forward and a backward raster scan.
SiteDistances chamfer_edt(const ImageU8& features, bool site_value, bool with_nearest)
{
    struct Step {
        int dx, dy;
        std::int32_t weight;
    };
    // Forward half of the 5x5 mask (neighbours already visited in raster order); backward = mirrored.
    // (±2, ±2) and (±2, 0) are omitted: sums of shorter steps at equal or lower cost.
    static constexpr Step forward[] = {{-1, -2, 11}, {1, -2, 11}, {-2, -1, 11}, {-1, -1, 7},
                                       {0, -1, 5},   {1, -1, 7},  {2, -1, 11},  {-1, 0, 5}};
    constexpr std::int32_t far = std::numeric_limits<std::int32_t>::max() / 2;
    const int w = features.width(), h = features.height();
    const auto f = features.plane(0);
    const auto at = [w](int x, int y) {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    };

    std::vector<std::int32_t> d(f.size(), far), nx(f.size(), -1), ny(f.size(), -1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if ((f[at(x, y)] != 0) == site_value) {
                d[at(x, y)] = 0;
                nx[at(x, y)] = x;
                ny[at(x, y)] = y;
            }
    const auto relax = [&](int x, int y, int sign) {
        const std::size_t i = at(x, y);
        for (const Step& s : forward) {
            const int qx = x + sign * s.dx, qy = y + sign * s.dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const std::size_t j = at(qx, qy);
            if (d[j] + s.weight < d[i]) {
                d[i] = d[j] + s.weight;
                nx[i] = nx[j];
                ny[i] = ny[j];
            }
        }
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) relax(x, y, 1);
    for (int y = h - 1; y >= 0; --y)
        for (int x = w - 1; x >= 0; --x) relax(x, y, -1);

    SiteDistances out;
    out.squared.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
        const double dist = static_cast<double>(d[i]) / 5.0;
        out.squared[i] = dist * dist;
    }
    if (with_nearest) {
        out.nearest_x = std::move(nx);
        out.nearest_y = std::move(ny);
    }
    return out;
}

}  // namespace

DistanceMethod parse_distance_method(const std::string& name)
{
    for (DistanceMethod m : {DistanceMethod::exact, DistanceMethod::jfa, DistanceMethod::chamfer})
        if (name == distance_method_name(m)) return m;
    throw InvalidArgument("distance method '" + name + "' is unknown (valid: exact, jfa, chamfer)");
}

const char* distance_method_name(DistanceMethod method)
{
    switch (method) {
        case DistanceMethod::exact:
            return "exact";
        case DistanceMethod::jfa:
            return "jfa";
        case DistanceMethod::chamfer:
            return "chamfer";
    }
    return "?";
}

ImageU8 features_below(const ImageF& image, float threshold)
{
    if (!(threshold >= 0.0f && threshold <= 1.0f))
        throw InvalidArgument("distance: threshold must be in [0, 1] (got " + number_text(threshold) + ")");
    if (image.empty()) throw InvalidArgument("distance: image is empty");
    const ImageF grey = io::to_luminance(image);
    ImageU8 out(image.width(), image.height(), 1);
    const auto lum = grey.plane(0);
    const auto dst = out.plane(0);
    for (std::size_t i = 0; i < lum.size(); ++i) dst[i] = lum[i] < threshold ? 1 : 0;
    return out;
}

ImageU8 features_nonzero(const ImageF& mask)
{
    if (mask.empty()) throw InvalidArgument("distance: mask is empty");
    ImageU8 out(mask.width(), mask.height(), 1);
    const auto dst = out.plane(0);
    for (int c = 0; c < mask.channels(); ++c) {
        const auto src = mask.plane(c);
        for (std::size_t i = 0; i < src.size(); ++i)
            if (src[i] != 0.0f) dst[i] = 1;
    }
    return out;
}

DistanceResult distance_transform(const ImageU8& features, const DistanceParams& params, const Exec& exec)
{
    if (exec.backend == Backend::cpu) return distance_transform_cpu(features, params);
    if (params.method == DistanceMethod::chamfer)
        throw InvalidArgument("distance: chamfer runs on the CPU backend (the GPU has exact and jfa)");
    if (!exec.context) throw InvalidArgument("distance_transform: the gpu backend needs a context (Exec::gpu)");
    return distance_transform_gpu(features, params, *exec.context, exec.pass_times);
}

DistanceResult distance_transform_cpu(const ImageU8& features, const DistanceParams& params)
{
    check_features(features);
    if (params.method == DistanceMethod::jfa)
        throw InvalidArgument("distance: jfa runs on the GPU backend (the CPU has exact and chamfer)");
    const int w = features.width(), h = features.height();
    const auto f = features.plane(0);
    std::size_t feature_count = 0;
    for (std::uint8_t v : f) feature_count += v != 0;
    const std::size_t other_count = f.size() - feature_count;
    if (feature_count == 0 && !params.allow_empty)
        throw InvalidArgument("distance: no feature pixel (the feature set of the " + std::to_string(w) + "x" +
                              std::to_string(h) + " image is empty)");
    if (params.signed_distance && other_count == 0 && !params.allow_empty)
        throw InvalidArgument(
            "distance: no non-feature pixel (every pixel is a feature: the signed distance "
            "inside is undefined)");

    DistanceResult result;
    result.distance = ImageF(w, h, 1);
    if (params.nearest) result.nearest = ImageF(w, h, 2);
    const auto transform = params.method == DistanceMethod::chamfer ? chamfer_edt : exact_edt;
    // Outside the features: distance to them (+); inside when signed: distance to the complement (-).
    // Unsigned, feature pixels are their own nearest at distance 0, which exact_edt gives as well.
    for (const bool inside : {false, true}) {
        if (inside && !params.signed_distance) break;
        const bool site_value = !inside;  // sites: features for outside, non-features for inside
        const std::size_t sites = inside ? other_count : feature_count;
        const bool want_pixel_value = inside;  // pixels written in this pass have (f != 0) == inside
        SiteDistances sd;
        if (sites > 0) sd = transform(features, site_value, params.nearest);
        const float sign = inside ? -1.0f : 1.0f;
        for (std::size_t i = 0; i < f.size(); ++i) {
            if (params.signed_distance && (f[i] != 0) != want_pixel_value) continue;
            const bool none = sites == 0;
            result.distance.plane(0)[i] = none ? sign * std::numeric_limits<float>::infinity()
                                               : sign * static_cast<float>(std::sqrt(sd.squared[i]));
            if (params.nearest) {
                result.nearest.plane(0)[i] = none ? -1.0f : static_cast<float>(sd.nearest_x[i]);
                result.nearest.plane(1)[i] = none ? -1.0f : static_cast<float>(sd.nearest_y[i]);
            }
        }
    }
    return result;
}

}  // namespace celkit::ops
