// CPU Laplace/Poisson solver against independent expectations: discrete-harmonic polynomials (x^2 - y^2,
// x*y) and x^2 + y^2 (5-point Laplacian 4) with Dirichlet borders, constants on cut and Neumann domains, the
// gauge of Dirichlet-free components, a dense solve of a system assembled here from the problem
// definition, CG and Jacobi against the direct solve, degenerate sizes and validation messages.
//
// The solution is stored as floats: comparisons with fp64 references allow its rounding (about 6e-8 of
// each value); integer-valued solutions round exactly and are compared at 1e-9. The report's residual is
// that of the solver's fp64 solution; relative_residuals() of the float image floors near 1e-7.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "laplace_test_util.hpp"

namespace celkit::ops {
namespace {

using namespace celkit::ops::test;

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

}  // namespace
}  // namespace celkit::ops
