// Transfer of scribbles, depth constraints and texture coordinates along a deformation
// (track/transfer.hpp).
#include "celkit/track/transfer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "celkit/ops/components.hpp"
#include "celkit/ops/laplace.hpp"

namespace celkit::track {

namespace {

bool defined(const ImageF& d, int x, int y) { return !std::isnan(d.at(x, y, 0)) && !std::isnan(d.at(x, y, 1)); }

bool inside(const ScenePoint& p, int width, int height)
{
    return p.x >= 0.0f && p.y >= 0.0f && p.x < static_cast<float>(width) && p.y < static_cast<float>(height);
}

// 4-connected components of equal label among pixels where `member` holds; -1 elsewhere.
ImageI32 components(const ImageI32& labels, const std::vector<unsigned char>& member, int& count)
{
    const std::int32_t* l = labels.data().data();
    const ops::Components c = ops::components4(
        labels.width(), labels.height(), [&](std::size_t i) { return member[i] != 0; },
        [&](std::size_t a, std::size_t b) { return l[a] == l[b]; });
    ImageI32 comp(labels.width(), labels.height(), 1, -1);
    std::copy(c.id.begin(), c.id.end(), comp.data().begin());
    count = c.count();
    return comp;
}

}  // namespace

std::optional<ScenePoint> move_point(const ImageF& d, ScenePoint p)
{
    const int w = d.width(), h = d.height();
    const float fx = p.x - 0.5f, fy = p.y - 0.5f;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
    // W moves pixel centres; between centres the displacement is interpolated.
    float sum = 0.0f, dx = 0.0f, dy = 0.0f;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const int qx = std::clamp(x0 + i, 0, w - 1), qy = std::clamp(y0 + j, 0, h - 1);
            if (!defined(d, qx, qy)) continue;
            const float wt = (i ? ax : 1.0f - ax) * (j ? ay : 1.0f - ay);
            sum += wt;
            dx += wt * (d.at(qx, qy, 0) - (static_cast<float>(qx) + 0.5f));
            dy += wt * (d.at(qx, qy, 1) - (static_cast<float>(qy) + 0.5f));
        }
    const int px = static_cast<int>(std::floor(p.x)), py = static_cast<int>(std::floor(p.y));
    if (px < 0 || py < 0 || px >= w || py >= h || !defined(d, px, py) || sum <= 1e-6f) return std::nullopt;
    return ScenePoint{p.x + dx / sum, p.y + dy / sum};
}

std::vector<Scribble> transfer_scribbles(const std::vector<Scribble>& scribbles, const ImageF& deformation, int width,
                                         int height)
{
    std::vector<Scribble> out;
    for (const Scribble& s : scribbles) {
        Scribble moved = s;
        moved.points.clear();
        for (const ScenePoint& p : s.points) {
            const std::optional<ScenePoint> q = move_point(deformation, p);
            if (q && inside(*q, width, height)) moved.points.push_back(*q);
        }
        if (!moved.points.empty()) out.push_back(std::move(moved));
    }
    return out;
}

std::vector<DepthConstraint> transfer_depth(const std::vector<DepthConstraint>& depth, const ImageF& deformation,
                                            int width, int height)
{
    std::vector<DepthConstraint> out;
    auto move = [&](const ScenePoint& p) {
        std::optional<ScenePoint> q = move_point(deformation, p);
        return q && inside(*q, width, height) ? q : std::nullopt;
    };
    for (const DepthConstraint& c : depth) {
        DepthConstraint m = c;
        if (c.kind == DepthKind::front_back) {
            const auto f = move(c.front), b = move(c.back);
            if (!f || !b) continue;
            m.front = *f, m.back = *b;
        } else {
            m.equal.clear();
            for (const ScenePoint& p : c.equal)
                if (const auto q = move(p)) m.equal.push_back(*q);
            if (m.equal.size() < 2) continue;
        }
        out.push_back(std::move(m));
    }
    return out;
}

CoordTransfer push_coords(const ImageF& coords, const ImageI32& labels, const ImageF& deformation,
                          const ImageI32& next_labels, const std::vector<Label>& scene_labels)
{
    const int w = labels.width(), h = labels.height();
    const int nw = next_labels.width(), nh = next_labels.height();
    ImageF acc(nw, nh, 2, 0.0f), weight(nw, nh, 1, 0.0f);
    auto textured = [&](int l) { return scene_labels[static_cast<std::size_t>(l)].kind == LabelKind::texture; };
    // One-sided differences toward a same-label, registered neighbour (0 if none).
    auto diff = [&](const ImageF& f, int x, int y, int dx, int dy, int c) {
        const int l = labels.at(x, y);
        auto ok = [&](int qx, int qy) {
            return qx >= 0 && qy >= 0 && qx < w && qy < h && labels.at(qx, qy) == l && defined(deformation, qx, qy);
        };
        if (ok(x + dx, y + dy)) return f.at(x + dx, y + dy, c) - f.at(x, y, c);
        if (ok(x - dx, y - dy)) return f.at(x, y, c) - f.at(x - dx, y - dy, c);
        return dx == 1 ? (c == 0 ? 1.0f : 0.0f) : (c == 1 ? 1.0f : 0.0f);  // identity when isolated
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int l = labels.at(x, y);
            if (!textured(l) || !defined(deformation, x, y)) continue;
            const Eigen::Vector2f q(deformation.at(x, y, 0), deformation.at(x, y, 1));
            Eigen::Matrix2f jw, jt;
            jw << diff(deformation, x, y, 1, 0, 0), diff(deformation, x, y, 0, 1, 0), diff(deformation, x, y, 1, 0, 1),
                diff(deformation, x, y, 0, 1, 1);
            jt << diff(coords, x, y, 1, 0, 0), diff(coords, x, y, 0, 1, 0), diff(coords, x, y, 1, 0, 1),
                diff(coords, x, y, 0, 1, 1);
            // dT/dq = J_T J_W^-1; a degenerate W (a fold) falls back to J_T.
            const float det = jw.determinant();
            const Eigen::Matrix2f slope = std::abs(det) > 1e-3f ? Eigen::Matrix2f(jt * jw.inverse()) : jt;
            const Eigen::Vector2f t(coords.at(x, y, 0), coords.at(x, y, 1));
            const float fx = q.x() - 0.5f, fy = q.y() - 0.5f;
            const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
            const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 2; ++i) {
                    const int cx = x0 + i, cy = y0 + j;
                    if (cx < 0 || cy < 0 || cx >= nw || cy >= nh || next_labels.at(cx, cy) != l) continue;
                    const float wt = (i ? ax : 1.0f - ax) * (j ? ay : 1.0f - ay);
                    const Eigen::Vector2f c(static_cast<float>(cx) + 0.5f, static_cast<float>(cy) + 0.5f);
                    const Eigen::Vector2f v = t + slope * (c - q);
                    acc.at(cx, cy, 0) += wt * v.x();
                    acc.at(cx, cy, 1) += wt * v.y();
                    weight.at(cx, cy) += wt;
                }
        }
    CoordTransfer out{ImageF(nw, nh, 2, 0.0f), ImageU8(nw, nh, 1, 0)};
    for (int y = 0; y < nh; ++y)
        for (int x = 0; x < nw; ++x)
            if (weight.at(x, y) >= 0.25f) {
                out.covered.at(x, y) = 1;
                out.coords.at(x, y, 0) = acc.at(x, y, 0) / weight.at(x, y);
                out.coords.at(x, y, 1) = acc.at(x, y, 1) / weight.at(x, y);
            }
    return out;
}

namespace {

// Thin-plate spline per region through at most kCentres covered pixels (every k-th), one per channel.
void thin_plate(const CoordTransfer& t, const ImageI32& comp, int regions, const std::vector<unsigned char>& textured,
                ImageF& out)
{
    constexpr std::size_t kCentres = 256;
    const int w = comp.width();
    std::vector<std::vector<std::size_t>> covered(static_cast<std::size_t>(regions)), open(static_cast<std::size_t>(regions));
    for (std::size_t i = 0; i < comp.data().size(); ++i) {
        const int r = comp.data()[i];
        if (r < 0 || !textured[i]) continue;
        (t.covered.data()[i] ? covered : open)[static_cast<std::size_t>(r)].push_back(i);
    }
    auto kernel = [](double r2) { return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0; };  // r^2 log r
    const std::size_t sw = static_cast<std::size_t>(w);
    for (int r = 0; r < regions; ++r) {
        const auto& cov = covered[static_cast<std::size_t>(r)];
        const auto& todo = open[static_cast<std::size_t>(r)];
        if (cov.empty() || todo.empty()) continue;
        const std::size_t stride = (cov.size() + kCentres - 1) / kCentres;
        std::vector<std::size_t> centres;
        for (std::size_t k = 0; k < cov.size(); k += stride) centres.push_back(cov[k]);
        const Eigen::Index n = static_cast<Eigen::Index>(centres.size());
        Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 3, n + 3);
        Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n + 3, 2);
        auto pos = [&](std::size_t i) {
            return Eigen::Vector2d(static_cast<double>(i % sw) + 0.5, static_cast<double>(i / sw) + 0.5);
        };
        for (Eigen::Index i = 0; i < n; ++i) {
            const Eigen::Vector2d pi = pos(centres[static_cast<std::size_t>(i)]);
            for (Eigen::Index j = 0; j < n; ++j) a(i, j) = kernel((pi - pos(centres[static_cast<std::size_t>(j)])).squaredNorm());
            a(i, n) = a(n, i) = 1.0;
            a(i, n + 1) = a(n + 1, i) = pi.x();
            a(i, n + 2) = a(n + 2, i) = pi.y();
            const std::size_t px = centres[static_cast<std::size_t>(i)];
            b(i, 0) = t.coords.data()[px];
            b(i, 1) = t.coords.data()[px + t.coords.plane_size()];
        }
        a.topLeftCorner(n, n).diagonal().array() += 1e-6;  // tiny regularisation against duplicate-like centres
        const Eigen::MatrixXd coef = a.fullPivLu().solve(b);
        for (std::size_t i : todo) {
            const Eigen::Vector2d p = pos(i);
            Eigen::Vector2d v = coef.row(n).transpose() + coef.row(n + 1).transpose() * p.x() + coef.row(n + 2).transpose() * p.y();
            for (Eigen::Index j = 0; j < n; ++j)
                v += coef.row(j).transpose() * kernel((p - pos(centres[static_cast<std::size_t>(j)])).squaredNorm());
            out.data()[i] = static_cast<float>(v.x());
            out.data()[i + out.plane_size()] = static_cast<float>(v.y());
        }
    }
}

}  // namespace

ImageF complete_coords(const CoordTransfer& t, const ImageI32& next_labels, const std::vector<Label>& scene_labels,
                       Extrapolation method, const ops::Exec& exec)
{
    const int w = next_labels.width(), h = next_labels.height();
    const std::size_t n = next_labels.plane_size();
    std::vector<unsigned char> textured(n, 0);
    for (std::size_t i = 0; i < n; ++i)
        textured[i] = scene_labels[static_cast<std::size_t>(next_labels.data()[i])].kind == LabelKind::texture ? 1 : 0;
    int regions = 0;
    const ImageI32 comp = components(next_labels, textured, regions);
    std::vector<unsigned char> has_cover(static_cast<std::size_t>(regions), 0);
    for (std::size_t i = 0; i < n; ++i)
        if (comp.data()[i] >= 0 && t.covered.data()[i]) has_cover[static_cast<std::size_t>(comp.data()[i])] = 1;

    ImageF out(w, h, 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool keep = t.covered.at(x, y) && textured[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
            out.at(x, y, 0) = keep ? t.coords.at(x, y, 0) : static_cast<float>(x) + 0.5f;
            out.at(x, y, 1) = keep ? t.coords.at(x, y, 1) : static_cast<float>(y) + 0.5f;
        }
    if (method == Extrapolation::thin_plate) {
        thin_plate(t, comp, regions, textured, out);
        return out;
    }
    // Harmonic, of the offset T(x) - x rather than T (a harmonic T with Neumann borders would stop
    // changing along the border's normal and smear the texture over the new pixels): one Laplace solve
    // over every region that has covered pixels.
    ops::LaplaceProblem p = ops::make_laplace_problem(w, h, 2);
    p.weights = ImageF(w, h, 2, 0.0f);
    p.values = t.coords;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) p.values.at(x, y, 0) -= static_cast<float>(x) + 0.5f, p.values.at(x, y, 1) -= static_cast<float>(y) + 0.5f;
    bool any_free = false;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int r = comp.at(x, y);
            if (r < 0 || !has_cover[static_cast<std::size_t>(r)]) {
                p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::outside);
                continue;
            }
            if (t.covered.at(x, y)) p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::dirichlet);
            else any_free = true;
            if (x + 1 < w && comp.at(x + 1, y) == r) p.weights.at(x, y, 0) = 1.0f;
            if (y + 1 < h && comp.at(x, y + 1) == r) p.weights.at(x, y, 1) = 1.0f;
        }
    if (!any_free) return out;
    const ImageF solved = ops::solve_laplace(p, {}, exec).solution;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (p.kind.at(x, y) == static_cast<std::uint8_t>(ops::PixelKind::free)) {
                out.at(x, y, 0) = solved.at(x, y, 0) + static_cast<float>(x) + 0.5f;
                out.at(x, y, 1) = solved.at(x, y, 1) + static_cast<float>(y) + 0.5f;
            }
    return out;
}

}  // namespace celkit::track
