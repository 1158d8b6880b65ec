// The registration lattice (track/registration.hpp): the support of a mask, the square lattice over it,
// and the dense deformation interpolated bilinearly from the lattice's corners. Shared by the CPU and GPU
// registration paths.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "celkit/ops/distance.hpp"
#include "celkit/track/registration.hpp"

namespace celkit::track {

namespace {

constexpr float nan = std::numeric_limits<float>::quiet_NaN();

}  // namespace

ImageU8 registration_support(const ImageU8& mask, int margin)
{
    if (mask.empty() || mask.channels() != 1)
        throw InvalidArgument("registration: mask must be a non-empty 1-channel image");
    if (margin < 0)
        throw InvalidArgument("registration: line_margin must be >= 0 (got " + std::to_string(margin) + ")");
    const auto m = mask.plane(0);
    if (std::none_of(m.begin(), m.end(), [](std::uint8_t v) { return v != 0; }))
        throw InvalidArgument("registration: the mask is empty (no non-zero pixel)");
    ImageU8 support(mask.width(), mask.height(), 1);
    const auto s = support.plane(0);
    if (margin == 0) {
        for (std::size_t i = 0; i < m.size(); ++i) s[i] = m[i] ? 1 : 0;
        return support;
    }
    ops::DistanceParams dp;
    dp.nearest = false;
    const ops::DistanceResult d = ops::distance_transform_cpu(mask, dp);
    const auto dist = d.distance.plane(0);
    const float limit = static_cast<float>(margin) + 1e-3f;
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = dist[i] <= limit ? 1 : 0;
    return support;
}

void check_registration_inputs(const ImageF& source, const ImageU8& mask, const ImageF& target, const RegistrationParams& p)
{
    if (source.empty() || source.channels() != 1)
        throw InvalidArgument("registration: source must be a 1-channel image");
    if (target.empty() || target.channels() != 1)
        throw InvalidArgument("registration: target must be a 1-channel image");
    if (mask.empty() || mask.channels() != 1) throw InvalidArgument("registration: mask must be a 1-channel image");
    if (mask.width() != source.width() || mask.height() != source.height())
        throw InvalidArgument("registration: mask (" + std::to_string(mask.width()) + "x" +
                              std::to_string(mask.height()) + ") and source (" + std::to_string(source.width()) + "x" +
                              std::to_string(source.height()) + ") differ in size");
    if (p.max_iterations < 1) throw InvalidArgument("registration: max_iterations must be >= 1");
    if (p.iterations_per_radius < 1) throw InvalidArgument("registration: iterations_per_radius must be >= 1");
    if (!(p.initial_radius >= 0.0f && p.initial_radius <= 1024.0f))
        throw InvalidArgument("registration: initial_radius must be in [0, 1024]");
    if (!(p.convergence > 0.0f)) throw InvalidArgument("registration: convergence must be > 0");
    if (!(p.line_threshold > 0.0f && p.line_threshold <= 1.0f))
        throw InvalidArgument("registration: line_threshold must be in (0, 1]");
    if (!(p.empty_weight > 0.0f && p.empty_weight <= 1.0f))
        throw InvalidArgument("registration: empty_weight must be in (0, 1]");
    if (!(p.pin_weight > 0.0f)) throw InvalidArgument("registration: pin_weight must be > 0");
    if (!(p.distinct_gap > 0.0f)) throw InvalidArgument("registration: distinct_gap must be > 0");
    if (!(p.displacement_prior >= 0.0f)) throw InvalidArgument("registration: displacement_prior must be >= 0");
    if (!(p.outside_distance >= 0.0f)) throw InvalidArgument("registration: outside_distance must be >= 0");
    if (std::isnan(p.max_distance)) throw InvalidArgument("registration: max_distance is NaN");
}

Lattice build_lattice(const ImageU8& mask, const RegistrationParams& params)
{
    if (params.cell < 2)
        throw InvalidArgument("registration: cell must be >= 2 px (got " + std::to_string(params.cell) + ")");
    const ImageU8 support = registration_support(mask, params.line_margin);
    const int w = support.width(), h = support.height();
    int xmin = w, ymin = h, xmax = -1, ymax = -1;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (support.at(x, y)) {
                xmin = std::min(xmin, x), xmax = std::max(xmax, x);
                ymin = std::min(ymin, y), ymax = std::max(ymax, y);
            }
    Lattice l;
    l.cell = params.cell;
    l.x0 = xmin;
    l.y0 = ymin;
    l.cells_x = (xmax - xmin) / params.cell + 1;
    l.cells_y = (ymax - ymin) / params.cell + 1;
    l.kept.assign(static_cast<std::size_t>(l.cells_x) * static_cast<std::size_t>(l.cells_y), 0);
    for (int y = ymin; y <= ymax; ++y)
        for (int x = xmin; x <= xmax; ++x)
            if (support.at(x, y))
                l.kept[static_cast<std::size_t>((y - ymin) / params.cell * l.cells_x + (x - xmin) / params.cell)] = 1;

    const int corners_x = l.cells_x + 1;
    l.corner_id.assign(static_cast<std::size_t>(corners_x) * static_cast<std::size_t>(l.cells_y + 1), -1);
    for (int j = 0; j <= l.cells_y; ++j)
        for (int i = 0; i <= l.cells_x; ++i) {
            const bool used =
                l.has_cell(i - 1, j - 1) || l.has_cell(i, j - 1) || l.has_cell(i - 1, j) || l.has_cell(i, j);
            if (!used) continue;
            l.corner_id[static_cast<std::size_t>(j * corners_x + i)] = static_cast<std::int32_t>(l.rest.size());
            l.rest.push_back({static_cast<float>(l.x0 + i * l.cell), static_cast<float>(l.y0 + j * l.cell)});
        }
    l.position = l.rest;
    return l;
}

ScenePoint Lattice::map(ScenePoint p) const
{
    const float fx = (p.x - static_cast<float>(x0)) / static_cast<float>(cell);
    const float fy = (p.y - static_cast<float>(y0)) / static_cast<float>(cell);
    if (!(fx >= 0.0f && fy >= 0.0f)) return {nan, nan};
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    if (!has_cell(i, j)) return {nan, nan};
    const float u = fx - static_cast<float>(i), v = fy - static_cast<float>(j);
    const ScenePoint& a = position[static_cast<std::size_t>(corner(i, j))];
    const ScenePoint& b = position[static_cast<std::size_t>(corner(i + 1, j))];
    const ScenePoint& c = position[static_cast<std::size_t>(corner(i, j + 1))];
    const ScenePoint& d = position[static_cast<std::size_t>(corner(i + 1, j + 1))];
    const float wa = (1 - u) * (1 - v), wb = u * (1 - v), wc = (1 - u) * v, wd = u * v;
    return {wa * a.x + wb * b.x + wc * c.x + wd * d.x, wa * a.y + wb * b.y + wc * c.y + wd * d.y};
}

ImageF dense_deformation(const Lattice& lattice, const ImageU8& mask)
{
    ImageF out(mask.width(), mask.height(), 2, nan);
    for (int y = 0; y < mask.height(); ++y)
        for (int x = 0; x < mask.width(); ++x) {
            if (!mask.at(x, y)) continue;
            const ScenePoint q = lattice.map({static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f});
            out.at(x, y, 0) = q.x;
            out.at(x, y, 1) = q.y;
        }
    return out;
}

}  // namespace celkit::track
