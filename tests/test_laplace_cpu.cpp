// CPU Laplace/Poisson solver against independent expectations: discrete-harmonic polynomials (x^2 - y^2,
// x*y) and x^2 + y^2 (5-point Laplacian 4) with Dirichlet borders, constants on cut and Neumann domains, the
// gauge of Dirichlet-free components, a dense solve of a system assembled here from the problem
// definition, CG and Jacobi against the direct solve, degenerate sizes and validation messages.
//
// The solution is stored as floats: comparisons with fp64 references allow its rounding (about 6e-8 of
// each value); integer-valued solutions round exactly and are compared at 1e-9. The report's residual is
// that of the solver's fp64 solution; relative_residuals() of the float image floors near 1e-7.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "celkit/ops/laplace.hpp"

namespace celkit::ops {
namespace {

constexpr auto outside = static_cast<std::uint8_t>(PixelKind::outside);
constexpr auto free_px = static_cast<std::uint8_t>(PixelKind::free);
constexpr auto dirichlet = static_cast<std::uint8_t>(PixelKind::dirichlet);

using Fn = std::function<double(int, int)>;

// Border pixels Dirichlet with value f(x, y) in every channel, interior free; channel c holds fs[c].
LaplaceProblem dirichlet_border(int w, int h, const std::vector<Fn>& fs)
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
LaplaceProblem random_problem(int w, int h, int channels, unsigned seed, bool with_rhs = false)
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

std::string error_of(const std::function<void()>& fn)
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
std::vector<Neighbour> neighbours(const LaplaceProblem& p, int x, int y)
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
double max_equation_error(const LaplaceProblem& p, const ImageF& f)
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
std::vector<double> dense_solution(const LaplaceProblem& p, int c)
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

double max_of(const std::vector<double>& v)
{
    return *std::max_element(v.begin(), v.end());
}

LaplaceParams with_method(LaplaceMethod method, double tolerance = 1e-5)
{
    LaplaceParams params;
    params.method = method;
    params.tolerance = tolerance;
    return params;
}

// ---- (a) analytic solutions ----

TEST(LaplaceCpu, HarmonicPolynomialsAndPoissonParaboloid)
{
    const int w = 23, h = 17;
    const Fn saddle = [](int x, int y) { return double(x * x - y * y); };
    const Fn product = [](int x, int y) { return double(x * y); };
    const Fn bowl = [](int x, int y) { return double(x * x + y * y); };
    LaplaceProblem p = dirichlet_border(w, h, {saddle, product, bowl});
    p.rhs = ImageF(w, h, 3, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) p.rhs.at(x, y, 2) = 4.0f;  // 5-point Laplacian of x^2 + y^2

    for (bool unit_weights_implicit : {false, true}) {
        if (unit_weights_implicit) p.weights = ImageF();
        const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
        double worst = 0.0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                worst = std::max(worst, std::abs(r.solution.at(x, y, 0) - saddle(x, y)));
                worst = std::max(worst, std::abs(r.solution.at(x, y, 1) - product(x, y)));
                worst = std::max(worst, std::abs(r.solution.at(x, y, 2) - bowl(x, y)));
            }
        EXPECT_LE(worst, 1e-9) << "implicit weights " << unit_weights_implicit;
        EXPECT_EQ(r.report.method, LaplaceMethod::direct);
        EXPECT_EQ(r.report.iterations, 0);
        EXPECT_TRUE(r.report.converged);
        EXPECT_LT(r.report.relative_residual, 1e-12);
        EXPECT_EQ(r.report.free_pixels, (w - 2) * (h - 2));
        EXPECT_EQ(r.report.gauge_components, 0);
        EXPECT_LT(max_of(relative_residuals(p, r.solution)), 1e-12);  // integers: stored exactly
    }
}

TEST(LaplaceCpu, MultigridMapsToDirectOnTheCpu)
{
    const LaplaceProblem p = dirichlet_border(9, 8, {[](int x, int y) { return double(x * y); }});
    const LaplaceResult r = solve_laplace(p, with_method(LaplaceMethod::multigrid), Exec::cpu());
    EXPECT_EQ(r.report.method, LaplaceMethod::direct);
    EXPECT_FLOAT_EQ(r.solution.at(4, 3), 12.0f);
}

// ---- (b) cut edges, Neumann boundaries, holes ----

TEST(LaplaceCpu, CutColumnGivesTwoConstants)
{
    const int w = 12, h = 6;
    LaplaceProblem p = make_laplace_problem(w, h, 2);
    for (int y = 0; y < h; ++y) p.weights.at(5, y, 0) = 0.0f;        // cuts (5,y)-(6,y)
    for (int x = 0; x < w; ++x) p.weights.at(x, h - 1, 1) = 123.0f;  // last row's down weights are ignored
    for (int y = 0; y < h; ++y) p.weights.at(w - 1, y, 0) = 55.0f;   // so are the last column's right weights
    p.kind.at(0, 0) = dirichlet;
    p.values.at(0, 0, 0) = 0.25f;
    p.values.at(0, 0, 1) = -2.0f;
    p.kind.at(11, 5) = dirichlet;
    p.values.at(11, 5, 0) = 0.75f;
    p.values.at(11, 5, 1) = 3.0f;
    const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            EXPECT_NEAR(r.solution.at(x, y, 0), x <= 5 ? 0.25 : 0.75, 1e-6) << x << "," << y;
            EXPECT_NEAR(r.solution.at(x, y, 1), x <= 5 ? -2.0 : 3.0, 1e-6) << x << "," << y;
        }
    EXPECT_EQ(r.report.gauge_components, 0);
    EXPECT_EQ(r.report.free_pixels, w * h - 2);
}

TEST(LaplaceCpu, NeumannStripIsConstant)
{
    for (bool vertical : {false, true}) {
        const int n = 40;
        LaplaceProblem p = make_laplace_problem(vertical ? 1 : n, vertical ? n : 1, 1);
        p.kind.data()[0] = dirichlet;
        p.values.data()[0] = 0.625f;
        const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
        for (float v : r.solution.data()) EXPECT_NEAR(v, 0.625, 1e-6);
        EXPECT_EQ(r.report.free_pixels, n - 1);
    }
}

TEST(LaplaceCpu, HoleSatisfiesEquationAndMaximumPrinciple)
{
    const int w = 30, h = 20;
    LaplaceProblem p = dirichlet_border(w, h, {[](int x, int y) { return std::sin(0.3 * x) * std::cos(0.5 * y); }});
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if ((x - 14) * (x - 14) + (y - 9) * (y - 9) < 25) p.kind.at(x, y) = outside;
    const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    EXPECT_LT(r.report.relative_residual, 1e-12);
    EXPECT_LT(max_equation_error(p, r.solution), 1e-6);  // float storage of O(1) values
    EXPECT_LT(max_of(relative_residuals(p, r.solution)), 1e-5);
    float lo = INFINITY, hi = -INFINITY;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (p.kind.at(x, y) == dirichlet) {
                lo = std::min(lo, p.values.at(x, y));
                hi = std::max(hi, p.values.at(x, y));
            }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (p.kind.at(x, y) == outside) {
                EXPECT_EQ(r.solution.at(x, y), 0.0f);
            } else {
                EXPECT_GE(r.solution.at(x, y), lo - 1e-6f);
                EXPECT_LE(r.solution.at(x, y), hi + 1e-6f);
            }
        }
}

// ---- (c) gauge ----

TEST(LaplaceCpu, DirichletFreeComponentIsConstantAtTheAnchor)
{
    const int w = 10, h = 8;
    LaplaceProblem p = make_laplace_problem(w, h, 2);
    const LaplaceResult zero = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    for (float v : zero.solution.data()) EXPECT_NEAR(v, 0.0, 1e-7);
    EXPECT_EQ(zero.report.gauge_components, 1);
    EXPECT_EQ(zero.report.free_pixels, w * h - 1);

    ImageF initial(w, h, 2);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (float& v : initial.data()) v = unit(rng);
    LaplaceParams params = with_method(LaplaceMethod::direct);
    params.initial = &initial;
    const LaplaceResult warm = solve_laplace_cpu(p, params);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            EXPECT_NEAR(warm.solution.at(x, y, 0), initial.at(0, 0, 0), 1e-6);
            EXPECT_NEAR(warm.solution.at(x, y, 1), initial.at(0, 0, 1), 1e-6);
        }
}

TEST(LaplaceCpu, GaugeProjectsPoissonRightHandSide)
{
    // Two components: the left (x < 6) has no Dirichlet pixel and an outside pixel at its scan start, so
    // its anchor is (1, 0); the right one has a Dirichlet pixel and must be left alone.
    const int w = 13, h = 9;
    LaplaceProblem p = make_laplace_problem(w, h, 1);
    p.rhs = ImageF(w, h, 1);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (float& v : p.rhs.data()) v = unit(rng);  // mean ~0.5: inconsistent without projection
    for (float& v : p.weights.data()) v = 0.5f + unit(rng);
    for (int y = 0; y < h; ++y) p.weights.at(5, y, 0) = 0.0f;
    p.kind.at(0, 0) = outside;
    p.kind.at(10, 4) = dirichlet;
    p.values.at(10, 4) = 1.5f;

    ImageF initial(w, h, 1, 0.0f);
    initial.at(1, 0) = 0.375f;
    const GaugedProblem g = apply_gauge(p, &initial);
    EXPECT_EQ(g.gauge_components, 1);
    EXPECT_EQ(g.free_pixels, w * h - 3);
    EXPECT_EQ(g.problem.kind.at(1, 0), dirichlet);
    EXPECT_EQ(g.problem.values.at(1, 0), 0.375f);
    double sum = 0.0, mean = 0.0;
    int count = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < 6; ++x)
            if (p.kind.at(x, y) == free_px) {
                mean += p.rhs.at(x, y);
                ++count;
            }
    mean /= count;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x < 6 && p.kind.at(x, y) == free_px) {
                EXPECT_NEAR(g.problem.rhs.at(x, y), p.rhs.at(x, y) - mean, 1e-6);
                sum += g.problem.rhs.at(x, y);
            } else if (x >= 6) {
                EXPECT_EQ(g.problem.rhs.at(x, y), p.rhs.at(x, y));
            }
        }
    EXPECT_NEAR(sum, 0.0, 1e-5);

    LaplaceParams params = with_method(LaplaceMethod::direct);
    params.initial = &initial;
    const LaplaceResult r = solve_laplace_cpu(p, params);
    EXPECT_EQ(r.solution.at(1, 0), 0.375f);
    EXPECT_EQ(r.solution.at(10, 4), 1.5f);
    EXPECT_LT(r.report.relative_residual, 1e-10);
    EXPECT_LT(max_equation_error(g.problem, r.solution), 1e-5);
    // The anchor's own (projected) equation holds too: the projected b sums to zero over the component.
    LaplaceProblem anchor_free = g.problem;
    anchor_free.kind.at(1, 0) = free_px;
    EXPECT_LT(max_equation_error(anchor_free, r.solution), 1e-5);
}

TEST(LaplaceCpu, IsolatedFreePixelsAreAnchored)
{
    LaplaceProblem p = make_laplace_problem(5, 5, 1);
    for (std::uint8_t& k : p.kind.data()) k = outside;
    p.kind.at(2, 2) = free_px;  // no edges at all
    p.kind.at(4, 0) = free_px;
    p.kind.at(4, 1) = free_px;
    p.weights.at(4, 0, 1) = 0.0f;  // edge exists but is cut: two isolated pixels
    p.kind.at(0, 4) = dirichlet;
    p.values.at(0, 4) = 0.5f;
    ImageF initial(5, 5, 1, 0.25f);
    LaplaceParams params = with_method(LaplaceMethod::direct);
    params.initial = &initial;
    const LaplaceResult r = solve_laplace_cpu(p, params);
    EXPECT_EQ(r.report.gauge_components, 3);
    EXPECT_EQ(r.report.free_pixels, 0);
    EXPECT_EQ(r.solution.at(2, 2), 0.25f);
    EXPECT_EQ(r.solution.at(4, 0), 0.25f);
    EXPECT_EQ(r.solution.at(4, 1), 0.25f);
    EXPECT_EQ(r.solution.at(0, 4), 0.5f);
    EXPECT_EQ(r.solution.at(0, 0), 0.0f);
}

TEST(LaplaceCpu, RandomWeightsMatchDenseSolve)
{
    for (unsigned seed : {1u, 2u, 3u}) {
        const LaplaceProblem p = random_problem(9, 7, 2, seed, seed == 3);
        const GaugedProblem g = apply_gauge(p, nullptr);
        const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
        EXPECT_LT(r.report.relative_residual, 1e-10) << seed;
        EXPECT_EQ(r.report.gauge_components, g.gauge_components);
        for (int c = 0; c < 2; ++c) {
            const std::vector<double> ref = dense_solution(g.problem, c);
            for (int y = 0; y < 7; ++y)
                for (int x = 0; x < 9; ++x)
                    EXPECT_NEAR(r.solution.at(x, y, c), ref[y * 9 + x],
                                1.5e-7 * std::max(1.0, std::abs(ref[y * 9 + x])))
                        << "seed " << seed << " at " << x << "," << y << " channel " << c;
        }
    }
}

TEST(LaplaceCpu, RandomWeightsResidual)
{
    const LaplaceProblem p = random_problem(64, 48, 3, 7, true);
    const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    const GaugedProblem g = apply_gauge(p, nullptr);
    EXPECT_LT(r.report.relative_residual, 1e-10);
    EXPECT_LT(max_of(relative_residuals(g.problem, r.solution)), 1e-5);  // of the float-rounded solution
    EXPECT_LT(max_equation_error(g.problem, r.solution), 1e-4);
}

// ---- (d) iterative methods ----

TEST(LaplaceCpu, ConjugateGradientsAgreeWithDirect)
{
    const LaplaceProblem p = random_problem(40, 30, 2, 11, true);
    const LaplaceResult direct = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    const LaplaceResult cg = solve_laplace_cpu(p, with_method(LaplaceMethod::cg, 1e-8));
    EXPECT_EQ(cg.report.method, LaplaceMethod::cg);
    EXPECT_GT(cg.report.iterations, 0);
    EXPECT_TRUE(cg.report.converged);
    EXPECT_LE(cg.report.relative_residual, 1e-8);
    float lo = INFINITY, hi = -INFINITY;
    for (float v : direct.solution.data()) lo = std::min(lo, v), hi = std::max(hi, v);
    for (std::size_t i = 0; i < direct.solution.data().size(); ++i)
        EXPECT_NEAR(cg.solution.data()[i], direct.solution.data()[i], 1e-4 * (hi - lo));

    // Warm start from the solution: at most one iteration (the float copy's residual is ~1e-7 < 1e-5).
    LaplaceParams warm = with_method(LaplaceMethod::cg, 1e-5);
    warm.initial = &direct.solution;
    EXPECT_LE(solve_laplace_cpu(p, warm).report.iterations, 1);
}

TEST(LaplaceCpu, ConjugateGradientsWarmStartFromExactSolution)
{
    const int w = 21, h = 15;
    const Fn saddle = [](int x, int y) { return double(x * x - y * y); };
    const LaplaceProblem p = dirichlet_border(w, h, {saddle});
    ImageF exact(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) exact.at(x, y) = float(saddle(x, y));
    LaplaceParams params = with_method(LaplaceMethod::cg, 1e-8);
    params.initial = &exact;
    const LaplaceResult r = solve_laplace_cpu(p, params);
    EXPECT_LE(r.report.iterations, 1);
    EXPECT_TRUE(r.report.converged);
    const LaplaceResult cold = solve_laplace_cpu(p, with_method(LaplaceMethod::cg, 1e-8));
    EXPECT_GT(cold.report.iterations, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) EXPECT_NEAR(cold.solution.at(x, y), saddle(x, y), 1e-4 * 600);
}

TEST(LaplaceCpu, IterationCapReportsNotConverged)
{
    const LaplaceProblem p = random_problem(40, 30, 1, 12);
    LaplaceParams params = with_method(LaplaceMethod::cg, 1e-12);
    params.max_iterations = 3;
    const LaplaceResult r = solve_laplace_cpu(p, params);
    EXPECT_EQ(r.report.iterations, 3);
    EXPECT_FALSE(r.report.converged);
    EXPECT_GT(r.report.relative_residual, 1e-12);
}

TEST(LaplaceCpu, JacobiAgreesWithDirect)
{
    const LaplaceProblem p = dirichlet_border(12, 10, {[](int x, int y) { return 0.1 * x + 0.05 * y * y; }});
    const LaplaceResult direct = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    const LaplaceResult jacobi = solve_laplace_cpu(p, with_method(LaplaceMethod::jacobi, 1e-7));
    EXPECT_EQ(jacobi.report.method, LaplaceMethod::jacobi);
    EXPECT_TRUE(jacobi.report.converged);
    EXPECT_GT(jacobi.report.iterations, 10);
    EXPECT_LE(jacobi.report.relative_residual, 1e-7);
    for (std::size_t i = 0; i < direct.solution.data().size(); ++i)
        EXPECT_NEAR(jacobi.solution.data()[i], direct.solution.data()[i], 1e-4);
}

// ---- (e) degenerate sizes ----

TEST(LaplaceCpu, OnePixel)
{
    LaplaceProblem p = make_laplace_problem(1, 1, 3);
    LaplaceResult r = solve_laplace_cpu(p, {});
    EXPECT_EQ(r.report.gauge_components, 1);
    EXPECT_EQ(r.report.free_pixels, 0);
    EXPECT_TRUE(r.report.converged);
    for (float v : r.solution.data()) EXPECT_EQ(v, 0.0f);

    ImageF initial(1, 1, 3, 0.7f);
    LaplaceParams params;
    params.initial = &initial;
    for (LaplaceMethod m : {LaplaceMethod::direct, LaplaceMethod::cg, LaplaceMethod::jacobi}) {
        params.method = m;
        r = solve_laplace_cpu(p, params);
        for (float v : r.solution.data()) EXPECT_EQ(v, 0.7f);
    }

    p.kind.at(0, 0) = dirichlet;
    p.values.at(0, 0, 1) = 0.5f;
    r = solve_laplace_cpu(p, {});
    EXPECT_EQ(r.solution.at(0, 0, 1), 0.5f);
    EXPECT_EQ(r.report.gauge_components, 0);

    p.kind.at(0, 0) = outside;
    r = solve_laplace_cpu(p, {});
    EXPECT_EQ(r.solution.at(0, 0, 1), 0.0f);
}

TEST(LaplaceCpu, AllOutsideAndAllDirichlet)
{
    LaplaceProblem p = random_problem(17, 5, 2, 4);
    for (std::uint8_t& k : p.kind.data()) k = outside;
    LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::cg));
    for (float v : r.solution.data()) EXPECT_EQ(v, 0.0f);
    EXPECT_EQ(r.report.free_pixels, 0);
    EXPECT_EQ(r.report.gauge_components, 0);
    EXPECT_TRUE(r.report.converged);

    for (std::uint8_t& k : p.kind.data()) k = dirichlet;
    r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    for (std::size_t i = 0; i < r.solution.data().size(); ++i) EXPECT_EQ(r.solution.data()[i], p.values.data()[i]);
}

TEST(LaplaceCpu, LinesAreLinear)
{
    for (bool vertical : {false, true}) {
        const int n = 37;
        LaplaceProblem p = make_laplace_problem(vertical ? 1 : n, vertical ? n : 1, 1);
        p.kind.data()[0] = dirichlet;
        p.kind.data()[n - 1] = dirichlet;
        p.values.data()[n - 1] = float(n - 1);
        for (LaplaceMethod m : {LaplaceMethod::direct, LaplaceMethod::cg}) {
            const LaplaceResult r = solve_laplace_cpu(p, with_method(m, 1e-10));
            for (int i = 0; i < n; ++i) EXPECT_NEAR(r.solution.data()[i], i, m == LaplaceMethod::direct ? 1e-9 : 1e-6);
        }
    }
}

TEST(LaplaceCpu, Large333x257)
{
    const LaplaceProblem p = random_problem(333, 257, 1, 21, true);
    const auto start = std::chrono::steady_clock::now();
    const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(r.report.relative_residual, 1e-9);
    EXPECT_LT(max_of(relative_residuals(apply_gauge(p, nullptr).problem, r.solution)), 1e-5);
    EXPECT_GT(r.report.free_pixels, 333 * 257 * 8 / 10);
    EXPECT_LT(seconds, 2.0);  // about 0.1 s in release builds; generous for sanitizer builds
}

// ---- (f) validation ----

TEST(LaplaceCpu, ValidateNamesTheField)
{
    const LaplaceProblem good = make_laplace_problem(17, 5, 2);
    EXPECT_NO_THROW(validate(good));

    LaplaceProblem p = good;
    p.weights.at(3, 4, 0) = -1.0f;
    EXPECT_MESSAGE(validate(p), "weights", "channel 0", "(3, 4)", "negative", "-1");
    p = good;
    p.weights.at(16, 2, 1) = NAN;
    EXPECT_MESSAGE(validate(p), "weights", "channel 1", "(16, 2)", "not finite");
    p = good;
    p.weights.at(0, 0, 1) = INFINITY;
    EXPECT_MESSAGE(validate(p), "weights", "not finite");
    p = good;
    p.kind.at(2, 1) = 7;
    EXPECT_MESSAGE(validate(p), "kind", "(2, 1)", "7");
    p = good;
    p.weights = ImageF(17, 5, 1, 1.0f);
    EXPECT_MESSAGE(validate(p), "weights must be 2 channels of 17x5", "got 1 channels of 17x5");
    p = good;
    p.weights = ImageF(5, 17, 2, 1.0f);
    EXPECT_MESSAGE(validate(p), "weights must be 2 channels of 17x5");
    p = good;
    p.rhs = ImageF(17, 5, 3);
    EXPECT_MESSAGE(validate(p), "rhs");
    p = good;
    p.rhs = ImageF(16, 5, 2);
    EXPECT_MESSAGE(validate(p), "rhs");
    p = good;
    p.values = ImageF(17, 4, 2);
    EXPECT_MESSAGE(validate(p), "values");
    p = good;
    p.values = ImageF();
    EXPECT_MESSAGE(validate(p), "values");
    p = good;
    p.values.at(1, 1, 1) = NAN;
    EXPECT_MESSAGE(validate(p), "values", "not finite");
    p = good;
    p.rhs = ImageF(17, 5, 2);
    p.rhs.at(0, 4, 0) = -INFINITY;
    EXPECT_MESSAGE(validate(p), "rhs", "not finite");
    p = good;
    p.kind = ImageU8();
    EXPECT_MESSAGE(validate(p), "kind");

    // The solvers validate too, and check the warm start's shape.
    p = good;
    p.kind.at(0, 0) = 3;
    EXPECT_MESSAGE(solve_laplace_cpu(p, {}), "kind");
    EXPECT_MESSAGE(solve_laplace(p, {}, Exec::cpu()), "kind");
    const ImageF wrong(17, 5, 1);
    LaplaceParams params;
    params.initial = &wrong;
    EXPECT_MESSAGE(solve_laplace_cpu(good, params), "initial", "2 channels of 17x5");
    EXPECT_MESSAGE(apply_gauge(good, &wrong), "initial");
    params = {};
    params.tolerance = -1.0;
    EXPECT_MESSAGE(solve_laplace_cpu(good, params), "tolerance");
    params = {};
    params.max_iterations = -2;
    EXPECT_MESSAGE(solve_laplace_cpu(good, params), "max_iterations");
    EXPECT_MESSAGE(relative_residuals(good, ImageF(17, 5, 1)), "solution");
    EXPECT_MESSAGE(solve_laplace(good, {}, Exec{Backend::gpu, nullptr, nullptr}), "context");
}

TEST(LaplaceCpu, MethodNames)
{
    for (LaplaceMethod m : {LaplaceMethod::direct, LaplaceMethod::cg, LaplaceMethod::multigrid, LaplaceMethod::jacobi})
        EXPECT_EQ(parse_laplace_method(laplace_method_name(m)), m);
    EXPECT_STREQ(laplace_method_name(LaplaceMethod::multigrid), "multigrid");
    EXPECT_MESSAGE(parse_laplace_method("sor"), "sor", "direct", "cg", "multigrid", "jacobi");
}

}  // namespace
}  // namespace celkit::ops
