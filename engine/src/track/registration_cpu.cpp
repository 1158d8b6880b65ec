// As-rigid-as-possible registration on the CPU (track/registration.hpp; Sykora, Dingliana & Collins
// 2009, sections 3-4): block matching of every lattice cell against the clamped distance field of the
// target's lines, then the ARAP regularisation (per-cell 2D Procrustes fit, corners averaged over their
// cells), with a search radius that halves whenever the lattice settles. Single-threaded reference; the
// block matching dominates (cells x (2r+1)^2 x line pixels gathers).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "celkit/ops/distance.hpp"
#include "celkit/track/registration.hpp"
#include "distance_field.hpp"

namespace celkit::track {

namespace {

using detail::DistanceField;

struct Vec2 {
    float x = 0.0f, y = 0.0f;
};

struct Cell {
    int i = 0, j = 0;
    std::array<std::int32_t, 4> corners{};  // lattice corner ids: top-left, top-right, bottom-left, bottom-right
    std::size_t first = 0, count = 0;       // its line pixels in the (u, v) list
    float weight = 1.0f;                    // in the corner averaging
};

struct Pin {
    std::size_t cell = 0;
    float u = 0.0f, v = 0.0f;  // bilinear coordinates of `from` in its cell
    Vec2 from, to;
};

Vec2 bilinear(const std::array<Vec2, 4>& q, float u, float v)
{
    const float wa = (1 - u) * (1 - v), wb = u * (1 - v), wc = (1 - u) * v, wd = u * v;
    return {wa * q[0].x + wb * q[1].x + wc * q[2].x + wd * q[3].x,
            wa * q[0].y + wb * q[1].y + wc * q[2].y + wd * q[3].y};
}

DistanceField target_distance(const ImageF& target, float threshold, float max_distance, float outside)
{
    ops::DistanceParams dp;
    dp.nearest = false;
    dp.allow_empty = true;  // a target without lines: every displacement costs the same
    const ops::DistanceResult r = ops::distance_transform_cpu(ops::features_below(target, threshold), dp);
    DistanceField f;
    f.w = target.width();
    f.h = target.height();
    f.outside = std::min(outside, max_distance);
    const auto src = r.distance.plane(0);
    f.d.resize(src.size());
    for (std::size_t i = 0; i < src.size(); ++i) f.d[i] = std::min(src[i], max_distance);
    return f;
}

}  // namespace

Registration register_frames_cpu(const ImageF& source, const ImageU8& mask, const ImageF& target,
                                 const std::vector<RegistrationPin>& pins, const RegistrationParams& params)
{
    check_registration_inputs(source, mask, target, params);
    Registration out;
    out.lattice = build_lattice(mask, params);
    Lattice& lat = out.lattice;
    const int cs = lat.cell;
    const float cell_f = static_cast<float>(cs);
    const float max_distance = params.max_distance > 0.0f ? params.max_distance : 2.0f * cell_f;
    const DistanceField field = target_distance(target, params.line_threshold, max_distance, params.outside_distance);
    const ImageU8 support = registration_support(mask, params.line_margin);

    // Kept cells (compact list) and each one's line pixels as bilinear coordinates in the cell.
    std::vector<std::int32_t> cell_of_grid(lat.kept.size(), -1);
    std::vector<Cell> cells;
    for (int j = 0; j < lat.cells_y; ++j)
        for (int i = 0; i < lat.cells_x; ++i) {
            if (!lat.has_cell(i, j)) continue;
            cell_of_grid[static_cast<std::size_t>(j * lat.cells_x + i)] = static_cast<std::int32_t>(cells.size());
            Cell c;
            c.i = i;
            c.j = j;
            c.corners = {lat.corner(i, j), lat.corner(i + 1, j), lat.corner(i, j + 1), lat.corner(i + 1, j + 1)};
            cells.push_back(c);
        }
    std::vector<Vec2> uv;
    for (Cell& c : cells) {
        c.first = uv.size();
        const int cx = lat.x0 + c.i * cs, cy = lat.y0 + c.j * cs;
        for (int y = cy; y < std::min(cy + cs, source.height()); ++y)
            for (int x = cx; x < std::min(cx + cs, source.width()); ++x)
                if (support.at(x, y) && source.at(x, y) < params.line_threshold)
                    uv.push_back(
                        {(static_cast<float>(x - cx) + 0.5f) / cell_f, (static_cast<float>(y - cy) + 0.5f) / cell_f});
        c.count = uv.size() - c.first;
        c.weight = std::clamp(static_cast<float>(c.count) / cell_f, params.empty_weight, 1.0f);
    }
    out.line_pixels = static_cast<int>(uv.size());

    std::vector<Pin> pin_list;
    for (const RegistrationPin& p : pins) {
        const float fx = (p.first.x - static_cast<float>(lat.x0)) / cell_f,
                    fy = (p.first.y - static_cast<float>(lat.y0)) / cell_f;
        if (!(fx >= 0.0f && fy >= 0.0f && std::isfinite(p.second.x) && std::isfinite(p.second.y))) continue;
        const int i = static_cast<int>(fx), j = static_cast<int>(fy);
        if (!lat.has_cell(i, j)) continue;
        pin_list.push_back({static_cast<std::size_t>(cell_of_grid[static_cast<std::size_t>(j * lat.cells_x + i)]),
                            fx - static_cast<float>(i),
                            fy - static_cast<float>(j),
                            {p.first.x, p.first.y},
                            {p.second.x, p.second.y}});
    }

    std::vector<Vec2> pos(lat.position.size()), rest(lat.rest.size());
    for (std::size_t k = 0; k < pos.size(); ++k) pos[k] = rest[k] = {lat.rest[k].x, lat.rest[k].y};
    const auto corners_of = [&](const Cell& c, const std::vector<Vec2>& p) {
        return std::array<Vec2, 4>{p[static_cast<std::size_t>(c.corners[0])], p[static_cast<std::size_t>(c.corners[1])],
                                   p[static_cast<std::size_t>(c.corners[2])],
                                   p[static_cast<std::size_t>(c.corners[3])]};
    };

    std::vector<Vec2> disp(cells.size());
    std::vector<float> distinct(cells.size(), 1.0f);  // per cell: distinctiveness of its match, in [empty_weight, 1]
    std::vector<float> energies;                      // one cell's block-matching energies
    std::vector<std::uint8_t> matched(cells.size());
    std::vector<Vec2> px;               // current positions of one cell's line pixels
    std::vector<std::ptrdiff_t> base;   // their nearest pixel indices (fast path)
    std::vector<Vec2> acc(pos.size());  // corner averaging: weighted sums
    std::vector<float> acc_w(pos.size());
    std::vector<std::array<Vec2, 4>> prediction(cells.size());
    const std::size_t fw = static_cast<std::size_t>(field.w);

    float radius = params.initial_radius;
    int iteration = 0, level_iterations = 0;
    while (iteration < params.max_iterations) {
        ++iteration;
        const int r = static_cast<int>(std::floor(radius));
        // Block matching per cell.
        for (std::size_t ci = 0; ci < cells.size(); ++ci) {
            const Cell& c = cells[ci];
            matched[ci] = c.count > 0;
            disp[ci] = {};
            if (!c.count) continue;
            const std::array<Vec2, 4> q = corners_of(c, pos);
            px.resize(c.count);
            int bx0 = field.w, by0 = field.h, bx1 = -1, by1 = -1;
            for (std::size_t k = 0; k < c.count; ++k) {
                px[k] = bilinear(q, uv[c.first + k].x, uv[c.first + k].y);
                const int nx = static_cast<int>(std::floor(px[k].x)), ny = static_cast<int>(std::floor(px[k].y));
                bx0 = std::min(bx0, nx), bx1 = std::max(bx1, nx), by0 = std::min(by0, ny), by1 = std::max(by1, ny);
            }
            const bool inside = bx0 - r >= 0 && by0 - r >= 0 && bx1 + r < field.w && by1 + r < field.h;
            if (inside) {
                base.resize(c.count);
                for (std::size_t k = 0; k < c.count; ++k)
                    base[k] = static_cast<std::ptrdiff_t>(std::floor(px[k].y)) * static_cast<std::ptrdiff_t>(fw) +
                              static_cast<std::ptrdiff_t>(std::floor(px[k].x));
            }
            // Energy of a displacement: the data term plus the weak prior lambda * n * |d|^2, which keeps
            // cells from sliding along their lines (aperture) when the data cannot tell.
            const float prior = params.displacement_prior * static_cast<float>(c.count);
            const int side = 2 * r + 1;
            energies.resize(static_cast<std::size_t>(side) * static_cast<std::size_t>(side));
            float best = 0.0f;
            int best_dx = 0, best_dy = 0, best_d2 = -1;
            for (int dy = -r; dy <= r; ++dy)
                for (int dx = -r; dx <= r; ++dx) {
                    const int d2 = dx * dx + dy * dy;
                    float e = prior * static_cast<float>(d2);
                    if (inside) {
                        const std::ptrdiff_t off =
                            static_cast<std::ptrdiff_t>(dy) * static_cast<std::ptrdiff_t>(fw) + dx;
                        const float* d = field.d.data() + off;
                        for (std::size_t k = 0; k < c.count; ++k) e += d[base[k]];
                    } else {
                        for (std::size_t k = 0; k < c.count; ++k)
                            e += field.nearest(static_cast<int>(std::floor(px[k].x)) + dx,
                                               static_cast<int>(std::floor(px[k].y)) + dy);
                    }
                    energies[static_cast<std::size_t>((dy + r) * side + dx + r)] = e;
                    // Exact ties go to the shortest displacement.
                    if (best_d2 < 0 || e < best || (e == best && d2 < best_d2))
                        best = e, best_dx = dx, best_dy = dy, best_d2 = d2;
                }
            // Distinctiveness: how much worse per line pixel the best displacement at least 3 px away is.
            // Periodic texture (hatching) and straight lines (aperture) give ~0; such cells get a low
            // weight in the averaging, so that distinct neighbours decide.
            if (r >= 3) {
                float second = std::numeric_limits<float>::infinity();
                for (int dy = -r; dy <= r; ++dy)
                    for (int dx = -r; dx <= r; ++dx)
                        if (std::max(std::abs(dx - best_dx), std::abs(dy - best_dy)) >= 3)
                            second = std::min(second, energies[static_cast<std::size_t>((dy + r) * side + dx + r)]);
                const float gap = (second - best) / static_cast<float>(c.count);
                distinct[ci] = std::clamp(gap / params.distinct_gap, params.empty_weight, 1.0f);
            }
            // Sub-pixel refinement: pattern search on the bilinear energy, steps 1/2, 1/4, 1/8 px; a
            // move must strictly lower the energy, so an exact match stays where it is.
            const auto energy = [&](float dx, float dy) {
                float e = prior * (dx * dx + dy * dy);
                for (std::size_t k = 0; k < c.count; ++k) e += field.bilinear(px[k].x + dx, px[k].y + dy);
                return e;
            };
            Vec2 d{static_cast<float>(best_dx), static_cast<float>(best_dy)};
            float e0 = energy(d.x, d.y);
            for (float step = 0.5f; step > 0.1f; step *= 0.5f) {
                const std::array<Vec2, 4> moves{{{step, 0.0f}, {-step, 0.0f}, {0.0f, step}, {0.0f, -step}}};
                for (const Vec2& m : moves) {
                    const float e = energy(d.x + m.x, d.y + m.y);
                    if (e < e0) e0 = e, d = {d.x + m.x, d.y + m.y};
                }
            }
            disp[ci] = d;
        }

        // Cells without line pixels follow their neighbours: mean displacement of matched 8-neighbours,
        // ring by ring outwards.
        for (bool changed = true; changed;) {
            changed = false;
            std::vector<std::size_t> newly;
            for (std::size_t ci = 0; ci < cells.size(); ++ci) {
                if (matched[ci]) continue;
                Vec2 sum;
                int n = 0;
                for (int dj = -1; dj <= 1; ++dj)
                    for (int di = -1; di <= 1; ++di) {
                        const int ni = cells[ci].i + di, nj = cells[ci].j + dj;
                        if ((di == 0 && dj == 0) || !lat.has_cell(ni, nj)) continue;
                        const auto nc =
                            static_cast<std::size_t>(cell_of_grid[static_cast<std::size_t>(nj * lat.cells_x + ni)]);
                        if (!matched[nc]) continue;
                        sum.x += disp[nc].x, sum.y += disp[nc].y, ++n;
                    }
                if (n) {
                    disp[ci] = {sum.x / static_cast<float>(n), sum.y / static_cast<float>(n)};
                    newly.push_back(ci);
                }
            }
            for (std::size_t ci : newly) matched[ci] = 1;
            changed = !newly.empty();
        }

        // ARAP: per cell the rigid fit of the rest corners to the displaced corners.
        std::fill(acc.begin(), acc.end(), Vec2{});
        std::fill(acc_w.begin(), acc_w.end(), 0.0f);
        for (std::size_t ci = 0; ci < cells.size(); ++ci) {
            const Cell& c = cells[ci];
            const std::array<Vec2, 4> a = corners_of(c, rest);
            std::array<Vec2, 4> b = corners_of(c, pos);
            Vec2 ac, bc;
            for (int k = 0; k < 4; ++k) {
                b[k].x += disp[ci].x, b[k].y += disp[ci].y;
                ac.x += 0.25f * a[k].x, ac.y += 0.25f * a[k].y;
                bc.x += 0.25f * b[k].x, bc.y += 0.25f * b[k].y;
            }
            float num = 0.0f, den = 0.0f;
            for (int k = 0; k < 4; ++k) {
                const float ax = a[k].x - ac.x, ay = a[k].y - ac.y, bx = b[k].x - bc.x, by = b[k].y - bc.y;
                num += ax * by - ay * bx;
                den += ax * bx + ay * by;
            }
            const float theta = std::atan2(num, den), co = std::cos(theta), si = std::sin(theta);
            for (int k = 0; k < 4; ++k) {
                const float ax = a[k].x - ac.x, ay = a[k].y - ac.y;
                prediction[ci][static_cast<std::size_t>(k)] = {co * ax - si * ay + bc.x, si * ax + co * ay + bc.y};
                const auto id = static_cast<std::size_t>(c.corners[static_cast<std::size_t>(k)]);
                const float wc = c.weight * distinct[ci];
                acc[id].x += wc * prediction[ci][static_cast<std::size_t>(k)].x;
                acc[id].y += wc * prediction[ci][static_cast<std::size_t>(k)].y;
                acc_w[id] += wc;
            }
        }
        // Pins: the pinned cell's rigid prediction shifted so that it carries `from` onto `to`.
        for (const Pin& p : pin_list) {
            const std::array<Vec2, 4>& q = prediction[p.cell];
            const Vec2 at = bilinear(q, p.u, p.v);
            const Vec2 shift{p.to.x - at.x, p.to.y - at.y};
            for (std::size_t k = 0; k < 4; ++k) {
                const auto id = static_cast<std::size_t>(cells[p.cell].corners[k]);
                acc[id].x += params.pin_weight * (q[k].x + shift.x);
                acc[id].y += params.pin_weight * (q[k].y + shift.y);
                acc_w[id] += params.pin_weight;
            }
        }
        double moved = 0.0;
        for (std::size_t k = 0; k < pos.size(); ++k) {
            const Vec2 next{acc[k].x / acc_w[k], acc[k].y / acc_w[k]};
            moved += std::hypot(next.x - pos[k].x, next.y - pos[k].y);
            pos[k] = next;
        }
        moved /= static_cast<double>(pos.size());
        ++level_iterations;
        if (moved < static_cast<double>(params.convergence) || level_iterations >= params.iterations_per_radius) {
            radius *= 0.5f;
            level_iterations = 0;
            if (radius < 1.0f) break;
        }
    }
    out.iterations = iteration;

    for (std::size_t k = 0; k < pos.size(); ++k) lat.position[k] = {pos[k].x, pos[k].y};
    double energy = 0.0;
    for (const Cell& c : cells) {
        const std::array<Vec2, 4> q = corners_of(c, pos);
        for (std::size_t k = 0; k < c.count; ++k) {
            const Vec2 p = bilinear(q, uv[c.first + k].x, uv[c.first + k].y);
            energy += static_cast<double>(field.bilinear(p.x, p.y));
        }
    }
    out.final_energy = energy;
    out.deformation = dense_deformation(lat, mask);
    return out;
}

}  // namespace celkit::track
