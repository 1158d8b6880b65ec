// CPU Laplace solver, continued: CG and Jacobi against the direct solve, warm starts and iteration caps,
// degenerate sizes, and the validation messages (see test_laplace_cpu.cpp for the analytic cases).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "laplace_test_util.hpp"

namespace celkit::ops {
namespace {

using namespace celkit::ops::test;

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
    // Its time is measured by `celkit bench laplace`, not asserted here (a loaded machine took 2.4 s).
    const LaplaceProblem p = random_problem(333, 257, 1, 21, true);
    const LaplaceResult r = solve_laplace_cpu(p, with_method(LaplaceMethod::direct));
    EXPECT_LT(r.report.relative_residual, 1e-9);
    EXPECT_LT(max_of(relative_residuals(apply_gauge(p, nullptr).problem, r.solution)), 1e-5);
    EXPECT_GT(r.report.free_pixels, 333 * 257 * 8 / 10);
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
