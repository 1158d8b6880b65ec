// Shared by the CPU Laplace tests (test_laplace_cpu*.cpp): problem builders, an independent reading of
// the problem definition (neighbours, equation error) and a dense fp64 reference solve.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "celkit/ops/laplace.hpp"

namespace celkit::ops::test {

inline constexpr auto outside = static_cast<std::uint8_t>(PixelKind::outside);
inline constexpr auto free_px = static_cast<std::uint8_t>(PixelKind::free);
inline constexpr auto dirichlet = static_cast<std::uint8_t>(PixelKind::dirichlet);

using Fn = std::function<double(int, int)>;

// Border pixels Dirichlet with value f(x, y) in every channel, interior free; channel c holds fs[c].
inline LaplaceProblem dirichlet_border(int w, int h, const std::vector<Fn>& fs)
{
    LaplaceProblem p = make_laplace_problem(w, h, static_cast<int>(fs.size()));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
            p.kind.at(x, y) = border ? dirichlet : free_px;
            for (std::size_t c = 0; c < fs.size(); ++c)
                if (border) p.values.at(x, y, static_cast<int>(c)) = static_cast<float>(fs[c](x, y));
        }
    return p;
}

// Positive weights in [0.1, 10], ~5% Dirichlet pixels (values in [0, 1]), ~10% outside, fixed seed.
inline LaplaceProblem random_problem(int w, int h, int channels, unsigned seed, bool with_rhs = false)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), weight(0.1f, 10.0f);
    LaplaceProblem p = make_laplace_problem(w, h, channels);
    if (with_rhs) p.rhs = ImageF(w, h, channels);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float roll = unit(rng);
            p.kind.at(x, y) = roll < 0.05f ? dirichlet : (roll < 0.15f ? outside : free_px);
            p.weights.at(x, y, 0) = weight(rng);
            p.weights.at(x, y, 1) = weight(rng);
            for (int c = 0; c < channels; ++c) {
                p.values.at(x, y, c) = unit(rng);
                if (with_rhs) p.rhs.at(x, y, c) = unit(rng) - 0.5f;
            }
        }
    return p;
}

inline std::string error_of(const std::function<void()>& fn)
{
    try {
        fn();
    } catch (const InvalidArgument& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("wrong exception type: ") + e.what();
    }
    return "no exception";
}

#define EXPECT_MESSAGE(statement, ...)                                                                            \
    do {                                                                                                          \
        const std::string message_ = error_of([&] { statement; });                                                \
        for (const char* part_ : {__VA_ARGS__})                                                                   \
            EXPECT_NE(message_.find(part_), std::string::npos) << "'" << message_ << "' lacks '" << part_ << "'"; \
    } while (0)

// The neighbours of (x, y) in the problem definition, written out independently of the engine: the edge
// to the right uses weights channel 0 at the left end, the edge down channel 1 at the upper end.
struct Neighbour {
    int x, y;
    double w;
};
inline std::vector<Neighbour> neighbours(const LaplaceProblem& p, int x, int y)
{
    std::vector<Neighbour> out;
    if (p.kind.at(x, y) == outside) return out;
    const auto w_at = [&](int wx, int wy, int c) { return p.weights.empty() ? 1.0 : double(p.weights.at(wx, wy, c)); };
    const auto add = [&](int nx, int ny, double w) {
        if (nx >= 0 && ny >= 0 && nx < p.width() && ny < p.height() && p.kind.at(nx, ny) != outside)
            out.push_back({nx, ny, w});
    };
    if (x > 0) add(x - 1, y, w_at(x - 1, y, 0));
    if (x + 1 < p.width()) add(x + 1, y, w_at(x, y, 0));
    if (y > 0) add(x, y - 1, w_at(x, y - 1, 1));
    if (y + 1 < p.height()) add(x, y + 1, w_at(x, y, 1));
    return out;
}

// Largest |b_i - sum_j w_ij (f_j - f_i)| over free pixels and channels (Dirichlet neighbours read values).
inline double max_equation_error(const LaplaceProblem& p, const ImageF& f)
{
    double worst = 0.0;
    for (int c = 0; c < p.channels(); ++c)
        for (int y = 0; y < p.height(); ++y)
            for (int x = 0; x < p.width(); ++x) {
                if (p.kind.at(x, y) != free_px) continue;
                double flux = 0.0;
                for (const Neighbour& n : neighbours(p, x, y)) {
                    const double fj = p.kind.at(n.x, n.y) == dirichlet ? p.values.at(n.x, n.y, c) : f.at(n.x, n.y, c);
                    flux += n.w * (fj - f.at(x, y, c));
                }
                const double b = p.rhs.empty() ? 0.0 : p.rhs.at(x, y, c);
                worst = std::max(worst, std::abs(b - flux));
            }
    return worst;
}

// Dense fp64 solve of the free pixels' equations (PartialPivLU); returns every pixel like the solver.
inline std::vector<double> dense_solution(const LaplaceProblem& p, int c)
{
    const int w = p.width(), h = p.height();
    std::vector<int> number(static_cast<std::size_t>(w * h), -1);
    int n = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (p.kind.at(x, y) == free_px) number[y * w + x] = n++;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int i = number[y * w + x];
            if (i < 0) continue;
            // sum_j w (f_j - f_i) = b  <=>  sum_j w f_i - sum_free w f_j = -b + sum_dirichlet w g_j
            rhs(i) = p.rhs.empty() ? 0.0 : -double(p.rhs.at(x, y, c));
            for (const Neighbour& nb : neighbours(p, x, y)) {
                a(i, i) += nb.w;
                const int j = number[nb.y * w + nb.x];
                if (j >= 0)
                    a(i, j) -= nb.w;
                else
                    rhs(i) += nb.w * p.values.at(nb.x, nb.y, c);
            }
        }
    const Eigen::VectorXd f = a.partialPivLu().solve(rhs);
    std::vector<double> out(static_cast<std::size_t>(w * h), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int i = number[y * w + x];
            if (i >= 0)
                out[y * w + x] = f(i);
            else if (p.kind.at(x, y) == dirichlet)
                out[y * w + x] = p.values.at(x, y, c);
        }
    return out;
}

inline double max_of(const std::vector<double>& v)
{
    return *std::max_element(v.begin(), v.end());
}

inline LaplaceParams with_method(LaplaceMethod method, double tolerance = 1e-5)
{
    LaplaceParams params;
    params.method = method;
    params.tolerance = tolerance;
    return params;
}

}  // namespace celkit::ops::test
