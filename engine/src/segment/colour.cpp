// CIELab conversion and mean-shift clustering (segment/colour.hpp).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "celkit/segment/colour.hpp"

namespace celkit::segment {

namespace {

float to_linear(float c)
{
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float to_gamma(float c)
{
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

constexpr float kWhite[3] = {0.95047f, 1.0f, 1.08883f};  // D65

float lab_f(float t)
{
    return t > 216.0f / 24389.0f ? std::cbrt(t) : (24389.0f / 27.0f * t + 16.0f) / 116.0f;
}
float lab_f_inv(float f)
{
    return f * f * f > 216.0f / 24389.0f ? f * f * f : (116.0f * f - 16.0f) * 27.0f / 24389.0f;
}

float distance2(const Lab& a, const Lab& b)
{
    const float d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return d0 * d0 + d1 * d1 + d2 * d2;
}

}  // namespace

Lab srgb_to_lab(const std::array<float, 3>& rgb)
{
    const float r = to_linear(std::clamp(rgb[0], 0.0f, 1.0f)), g = to_linear(std::clamp(rgb[1], 0.0f, 1.0f)),
                b = to_linear(std::clamp(rgb[2], 0.0f, 1.0f));
    const float x = 0.4124564f * r + 0.3575761f * g + 0.1804375f * b;
    const float y = 0.2126729f * r + 0.7151522f * g + 0.0721750f * b;
    const float z = 0.0193339f * r + 0.1191920f * g + 0.9503041f * b;
    const float fx = lab_f(x / kWhite[0]), fy = lab_f(y / kWhite[1]), fz = lab_f(z / kWhite[2]);
    return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

std::array<float, 3> lab_to_srgb(const Lab& lab)
{
    const float fy = (lab[0] + 16.0f) / 116.0f, fx = fy + lab[1] / 500.0f, fz = fy - lab[2] / 200.0f;
    const float x = kWhite[0] * lab_f_inv(fx), y = kWhite[1] * lab_f_inv(fy), z = kWhite[2] * lab_f_inv(fz);
    const float r = 3.2404542f * x - 1.5371385f * y - 0.4985314f * z;
    const float g = -0.9692660f * x + 1.8760108f * y + 0.0415560f * z;
    const float b = 0.0556434f * x - 0.2040259f * y + 1.0572252f * z;
    return {std::clamp(to_gamma(std::max(r, 0.0f)), 0.0f, 1.0f), std::clamp(to_gamma(std::max(g, 0.0f)), 0.0f, 1.0f),
            std::clamp(to_gamma(std::max(b, 0.0f)), 0.0f, 1.0f)};
}

ImageF to_lab(const ImageF& image)
{
    const int c = image.channels();
    ImageF out(image.width(), image.height(), 3);
    // Cartoons are runs of equal colours: the last conversion is reused while the colour repeats
    // (exactly the same result, a fraction of the pow/cbrt calls).
    std::array<float, 3> last_rgb{-1.0f, -1.0f, -1.0f};
    Lab last_lab{};
    for (std::size_t p = 0; p < image.plane_size(); ++p) {
        std::array<float, 3> rgb{};
        const bool colour = c >= 3;
        for (int k = 0; k < 3; ++k) rgb[k] = image.plane(colour ? k : 0)[p];
        if (c == 2 || c == 4) {
            const float a = image.plane(c - 1)[p];
            for (float& v : rgb) v = v * a + (1.0f - a);
        }
        if (rgb != last_rgb) {
            last_rgb = rgb;
            last_lab = srgb_to_lab(rgb);
        }
        for (int k = 0; k < 3; ++k) out.plane(k)[p] = last_lab[k];
    }
    return out;
}

Clusters mean_shift(std::span<const Lab> points, std::span<const float> weights, const MeanShiftParams& params)
{
    if (points.size() != weights.size()) throw InvalidArgument("mean_shift: one weight per point");
    if (!(params.bandwidth > 0.0f)) throw InvalidArgument("mean_shift: bandwidth must be positive");
    const float h = params.bandwidth, h2 = h * h;
    // Uniform grid of cell size h: the points within h of x lie in the 27 cells around x's cell.
    auto cell = [h](float v) { return static_cast<long long>(std::floor(v / h)); };
    auto key = [](long long i, long long j, long long k) {
        return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL);
    };
    std::unordered_map<long long, std::vector<int>> grid;
    for (std::size_t i = 0; i < points.size(); ++i)
        grid[key(cell(points[i][0]), cell(points[i][1]), cell(points[i][2]))].push_back(static_cast<int>(i));

    std::vector<Lab> converged(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        Lab x = points[i];
        for (int it = 0; it < params.max_iterations; ++it) {
            double sum[3] = {0, 0, 0}, wsum = 0;
            const long long ci = cell(x[0]), cj = cell(x[1]), ck = cell(x[2]);
            for (long long a = ci - 1; a <= ci + 1; ++a)
                for (long long b = cj - 1; b <= cj + 1; ++b)
                    for (long long c = ck - 1; c <= ck + 1; ++c) {
                        const auto found = grid.find(key(a, b, c));
                        if (found == grid.end()) continue;
                        for (int q : found->second)
                            if (distance2(points[q], x) <= h2) {
                                for (int d = 0; d < 3; ++d) sum[d] += double(weights[q]) * points[q][d];
                                wsum += weights[q];
                            }
                    }
            if (wsum <= 0) break;
            const Lab next{static_cast<float>(sum[0] / wsum), static_cast<float>(sum[1] / wsum),
                           static_cast<float>(sum[2] / wsum)};
            const float moved2 = distance2(next, x);
            x = next;
            if (moved2 < 1e-6f * h2) break;
        }
        converged[i] = x;
    }
    // Heaviest points claim their modes first, so a cluster's colour is the mode its main mass reached.
    std::vector<int> order(points.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return weights[a] > weights[b]; });
    Clusters out;
    out.of_point.assign(points.size(), -1);
    std::vector<double> mass;
    for (int i : order) {
        int found = -1;
        for (std::size_t c = 0; c < out.modes.size() && found < 0; ++c)
            if (distance2(out.modes[c], converged[i]) <= 0.25f * h2) found = static_cast<int>(c);
        if (found < 0) {
            found = static_cast<int>(out.modes.size());
            out.modes.push_back(converged[i]);
            mass.push_back(0.0);
        }
        out.of_point[i] = found;
        mass[found] += weights[i];
    }
    // Heaviest cluster first (stable, deterministic ids).
    std::vector<int> rank(out.modes.size());
    std::iota(rank.begin(), rank.end(), 0);
    std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return mass[a] > mass[b]; });
    std::vector<int> new_id(rank.size());
    std::vector<Lab> modes(rank.size());
    for (std::size_t r = 0; r < rank.size(); ++r) {
        new_id[rank[r]] = static_cast<int>(r);
        modes[r] = out.modes[rank[r]];
    }
    for (int& c : out.of_point) c = new_id[c];
    out.modes = std::move(modes);
    return out;
}

}  // namespace celkit::segment
