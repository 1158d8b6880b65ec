// GPU Laplace solvers (multigrid-preconditioned CG, plain Jacobi) and CPU CG against the CPU direct
// solve (Eigen SimplicialLDLT, fp64) and analytic solutions, with the validation layer on. Agreement:
// |gpu - direct| <= 1e-4 * (data range) at every pixel; residuals are the fp64 ones of the returned
// fp32 solution (ops::relative_residuals), not the solver's own estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/laplace.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

using ops::LaplaceMethod;
using ops::LaplaceParams;
using ops::LaplaceProblem;
using ops::PixelKind;

constexpr auto kFree = static_cast<std::uint8_t>(PixelKind::free);
constexpr auto kDirichlet = static_cast<std::uint8_t>(PixelKind::dirichlet);
constexpr auto kOutside = static_cast<std::uint8_t>(PixelKind::outside);

// max |a - b| / (range of b), over pixels that are not outside.
double range_error(const LaplaceProblem& p, const ImageF& a, const ImageF& b)
{
    double lo = INFINITY, hi = -INFINITY, worst = 0.0;
    for (int c = 0; c < p.channels(); ++c)
        for (std::size_t i = 0; i < p.kind.plane_size(); ++i) {
            if (p.kind.data()[i] == kOutside) continue;
            lo = std::min(lo, double(b.plane(c)[i]));
            hi = std::max(hi, double(b.plane(c)[i]));
        }
    const double range = std::max(hi - lo, 1e-30);
    for (int c = 0; c < p.channels(); ++c)
        for (std::size_t i = 0; i < p.kind.plane_size(); ++i)
            if (p.kind.data()[i] != kOutside) {
                const double d = std::abs(double(a.plane(c)[i]) - double(b.plane(c)[i]));
                worst = std::isnan(d) ? INFINITY : std::max(worst, d / range);
            }
    return worst;
}

double max_residual(const LaplaceProblem& p, const ImageF& solution, const ImageF* initial = nullptr)
{
    const auto gauged = ops::apply_gauge(p, initial);
    const auto r = ops::relative_residuals(gauged.problem, solution);
    return *std::max_element(r.begin(), r.end());
}

// A cartoon-like domain: regions cut apart by zero-weight edges, holes of outside pixels, Dirichlet
// "silhouette" pixels on some region borders, random positive weights, a Poisson term in one region
// and a component with no Dirichlet pixel at all.
LaplaceProblem cartoon_problem(int w, int h, int channels, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> weight(0.2f, 5.0f), value(-1.0f, 1.0f), unit(0.0f, 1.0f);
    LaplaceProblem p = ops::make_laplace_problem(w, h, channels);
    p.weights = ImageF(w, h, 2);
    p.rhs = ImageF(w, h, channels);
    for (float& v : p.weights.data()) v = weight(rng);
    auto region = [&](int x, int y) { return (x * 3 < w ? 0 : x * 3 < 2 * w ? 1 : 2) + (y * 2 < h ? 0 : 3); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int r = region(x, y);
            // Cut edges between regions (Neumann), except a small opening from region 4 to 1.
            if (x + 1 < w && region(x + 1, y) != r) p.weights.at(x, y, 0) = 0.0f;
            if (y + 1 < h && region(x, y + 1) != r && !(r == 1 && x == w / 2)) p.weights.at(x, y, 1) = 0.0f;
            const float dx = x - 0.5f * w, dy = y - 0.3f * h;
            if (dx * dx + dy * dy < 0.01f * w * h) p.kind.at(x, y) = kOutside;  // a hole
            const bool border = (w > 1 && (x == 0 || x + 1 == w)) || (h > 1 && (y == 0 || y + 1 == h));
            if (r != 5 && (border || unit(rng) < 0.003f)) {
                p.kind.at(x, y) = kDirichlet;
                for (int c = 0; c < channels; ++c) p.values.at(x, y, c) = value(rng) + c;
            }
            if (r == 3)
                for (int c = 0; c < channels; ++c) p.rhs.at(x, y, c) = 0.01f * std::sin(0.1f * x + c);
            if (r == 5)  // no Dirichlet pixel: gauge, with a Poisson term of non-zero mean (projected)
                for (int c = 0; c < channels; ++c) p.rhs.at(x, y, c) = 0.002f;
        }
    return p;
}

struct Case {
    int w, h, channels;
};

class LaplaceGpu : public GpuTest {};

TEST_F(LaplaceGpu, MultigridMatchesDirectOnCartoonDomains)
{
    for (const Case& k : {Case{17, 5, 1}, Case{64, 48, 2}, Case{333, 257, 3}, Case{1, 77, 1}, Case{91, 1, 4}}) {
        SCOPED_TRACE(std::to_string(k.w) + "x" + std::to_string(k.h) + "x" + std::to_string(k.channels));
        const LaplaceProblem p = cartoon_problem(k.w, k.h, k.channels, 7u + k.w);
        const auto direct = ops::solve_laplace_cpu(p, {.method = LaplaceMethod::direct});
        std::vector<gpu::PassTime> times;
        const auto mg =
            ops::solve_laplace_gpu(p, {.method = LaplaceMethod::multigrid, .tolerance = 1e-5}, context(), &times);
        EXPECT_TRUE(mg.report.converged) << mg.report.relative_residual << " after " << mg.report.iterations
                                         << " cycles, " << mg.report.levels << " levels";
        EXPECT_LE(max_residual(p, mg.solution), 1e-5);
        EXPECT_NEAR(max_residual(p, mg.solution), mg.report.relative_residual, 1e-7);
        // The error is bounded by the condition number times the residual: on these domains (weights
        // varying 25x, regions held by a few Dirichlet pixels) 1e-5 gives ~1.5e-4 of the range, so the
        // 1e-4 agreement is checked at 1e-6 (mixed precision) and the 1e-5 solve against 1e-3.
        EXPECT_LE(range_error(p, mg.solution, direct.solution), 1e-3);
        EXPECT_GT(mg.report.iterations, 0);
        EXPECT_LE(mg.report.iterations, 30);  // measured: at most 14 (333x257)
        EXPECT_FALSE(times.empty());
        const auto tight = ops::solve_laplace_gpu(p, {.tolerance = 1e-6}, context());
        EXPECT_TRUE(tight.report.converged) << tight.report.relative_residual;
        EXPECT_LE(range_error(p, tight.solution, direct.solution), 1e-4);
    }
}

// Two islands at opposite corners of their box: most of the level-0 pipe kernels' segments hold no
// cell of the domain and skip their rows (laplace_active.comp). Each solve must still match the
// direct one, in the usual number of cycles, through one cache: a full-box cartoon domain first (its
// vectors are non-zero where the islands' skipped segments lie), then two island domains of the same
// box (same layout, new operators: the skipped segments' vectors are zeroed with each).
LaplaceProblem islands_problem(int w, int h, float radius, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> weight(0.2f, 5.0f), value(-1.0f, 1.0f);
    LaplaceProblem p = ops::make_laplace_problem(w, h, 2);
    p.weights = ImageF(w, h, 2);
    for (float& v : p.weights.data()) v = weight(rng);
    const float cx[2] = {0.16f * w, 0.84f * w}, cy[2] = {0.2f * h, 0.8f * h};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            p.kind.at(x, y) = kOutside;
            for (int k = 0; k < 2; ++k) {
                const float d = std::hypot(x + 0.5f - cx[k], y + 0.5f - cy[k]);
                if (d >= radius) continue;
                p.kind.at(x, y) = d >= radius - 1.5f ? kDirichlet : kFree;
                for (int c = 0; c < 2; ++c) p.values.at(x, y, c) = value(rng) + c;
            }
        }
    return p;
}

TEST_F(LaplaceGpu, SegmentsOutsideTheDomainSkipAndTheSolveStaysExact)
{
    const int w = 301, h = 203;
    ops::LaplaceGpuCache cache;
    const LaplaceProblem full = cartoon_problem(w, h, 2, 11u);
    const LaplaceProblem islands[2] = {islands_problem(w, h, 40.0f, 5u), islands_problem(w, h, 40.0f, 6u)};
    for (const LaplaceProblem* p : {&full, &islands[0], &islands[1]}) {
        SCOPED_TRACE(p == &full ? "full box" : p == &islands[0] ? "islands 1" : "islands 2");
        const auto direct = ops::solve_laplace_cpu(*p, {.method = LaplaceMethod::direct});
        const auto mg = ops::solve_laplace_gpu(*p, {.tolerance = 1e-5}, context(), nullptr, &cache);
        EXPECT_TRUE(mg.report.converged) << mg.report.relative_residual << " after " << mg.report.iterations;
        EXPECT_LE(mg.report.iterations, p == &full ? 30 : 8);  // measured: 5 and 6 on the islands
        EXPECT_LE(max_residual(*p, mg.solution), 1e-5);
        EXPECT_LE(range_error(*p, mg.solution, direct.solution), 1e-3);
    }
}

TEST_F(LaplaceGpu, AnalyticHarmonicSquare)
{
    // f = x^2 - y^2 is harmonic for the 5-point stencil as well: Dirichlet border, unit weights.
    const int w = 129, h = 100;
    LaplaceProblem p = ops::make_laplace_problem(w, h, 1);
    ImageF exact(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float u = (x - 60.0f) / 64.0f, v = (y - 40.0f) / 64.0f;
            exact.at(x, y) = u * u - v * v;
            if (x == 0 || y == 0 || x + 1 == w || y + 1 == h) {
                p.kind.at(x, y) = kDirichlet;
                p.values.at(x, y) = exact.at(x, y);
            }
        }
    const auto mg = ops::solve_laplace_gpu(p, {.tolerance = 1e-5}, context());
    EXPECT_TRUE(mg.report.converged);
    EXPECT_LE(range_error(p, mg.solution, exact), 1e-4);
}

TEST_F(LaplaceGpu, MixedPrecisionReachesTighterTolerance)
{
    const LaplaceProblem p = cartoon_problem(150, 97, 2, 3);
    const auto direct = ops::solve_laplace_cpu(p, {.method = LaplaceMethod::direct});
    const auto mg = ops::solve_laplace_gpu(p, {.tolerance = 1e-6}, context());
    EXPECT_TRUE(mg.report.mixed_precision);
    EXPECT_TRUE(mg.report.converged) << mg.report.relative_residual;
    EXPECT_LE(mg.report.relative_residual, 1e-6);
    // The fp32 image returned adds its rounding; still well below the fp32 path's 1e-5.
    EXPECT_LE(max_residual(p, mg.solution), 3e-6);
    EXPECT_LE(range_error(p, mg.solution, direct.solution), 1e-5);
}

// A square whose inside is cut from the outside along a circle (Neumann on both sides), held by the
// square's border and a Dirichlet segment inside: the cut runs between the coarse cells of every
// level. The prolongation follows it (laplace_pweights9.comp); plain black-box collapsing leaked
// through it and took 53 V-cycles here instead of 5 (CPU model).
TEST_F(LaplaceGpu, CutAlongACircleConvergesAtTheUsualRate)
{
    const int w = 257, h = 201;
    LaplaceProblem p = ops::make_laplace_problem(w, h, 1);
    auto inside = [&](int x, int y) {
        const float dx = x - 0.5f * w, dy = y - 0.5f * h;
        return dx * dx + dy * dy < 0.16f * h * h;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x + 1 < w && inside(x, y) != inside(x + 1, y)) p.weights.at(x, y, 0) = 0.0f;
            if (y + 1 < h && inside(x, y) != inside(x, y + 1)) p.weights.at(x, y, 1) = 0.0f;
            const bool border = x == 0 || y == 0 || x + 1 == w || y + 1 == h;
            const bool segment = inside(x, y) && std::abs(x - w / 2) < 2 && y < h / 2;
            if (border || segment) {
                p.kind.at(x, y) = kDirichlet;
                p.values.at(x, y) = border ? (x == 0 ? 1.0f : 0.0f) : 2.0f;
            }
        }
    const auto direct = ops::solve_laplace_cpu(p, {.method = LaplaceMethod::direct});
    const auto mg = ops::solve_laplace_gpu(p, {}, context());
    EXPECT_TRUE(mg.report.converged);
    EXPECT_LE(mg.report.iterations, 8);  // CPU model: 4 (PCG)
    EXPECT_LE(range_error(p, mg.solution, direct.solution), 1e-3);
}

TEST_F(LaplaceGpu, PlainJacobiOnSmallGrid)
{
    const LaplaceProblem p = cartoon_problem(23, 19, 2, 5);
    const auto direct = ops::solve_laplace_cpu(p, {.method = LaplaceMethod::direct});
    const auto jac = ops::solve_laplace_gpu(
        p, {.method = LaplaceMethod::jacobi, .tolerance = 1e-5, .max_iterations = 50000}, context());
    EXPECT_TRUE(jac.report.converged) << jac.report.relative_residual;
    EXPECT_GT(jac.report.iterations, 100);
    EXPECT_LE(max_residual(p, jac.solution), 1e-5);
    EXPECT_LE(range_error(p, jac.solution, direct.solution), 1e-4);
}

TEST_F(LaplaceGpu, CappedJacobiReportsItsResidual)
{
    const LaplaceProblem p = cartoon_problem(200, 150, 1, 5);
    const auto jac = ops::solve_laplace_gpu(p, {.method = LaplaceMethod::jacobi, .max_iterations = 200}, context());
    EXPECT_FALSE(jac.report.converged);
    EXPECT_EQ(jac.report.iterations, 200);
    EXPECT_NEAR(jac.report.relative_residual, max_residual(p, jac.solution), 1e-6);
}

TEST_F(LaplaceGpu, WarmStartConvergesFaster)
{
    const LaplaceProblem p = cartoon_problem(160, 120, 2, 9);
    const auto cold = ops::solve_laplace_gpu(p, {}, context());
    // A nearby problem (the next frame): values shifted slightly.
    LaplaceProblem next = p;
    for (float& v : next.values.data()) v += 1e-3f;
    const auto warm = ops::solve_laplace_gpu(next, {.initial = &cold.solution}, context());
    const auto cold_next = ops::solve_laplace_gpu(next, {}, context());
    EXPECT_TRUE(warm.report.converged);
    EXPECT_LT(warm.report.iterations, cold_next.report.iterations);
    EXPECT_LE(range_error(next, warm.solution, cold_next.solution), 1e-4);
    // Exact warm start: nothing to do.
    const auto again = ops::solve_laplace_gpu(p, {.initial = &cold.solution}, context());
    EXPECT_LE(again.report.iterations, 1);
}

TEST_F(LaplaceGpu, TwoRegionsAndGaugeComponent)
{
    // Left half Dirichlet 1 on its left column, right half Dirichlet 3 on its right column, cut between
    // them; a middle strip of outside pixels isolates a third component with no Dirichlet data.
    const int w = 40, h = 30;
    LaplaceProblem p = ops::make_laplace_problem(w, h, 1);
    p.weights = ImageF(w, h, 2, 1.0f);
    ImageF initial(w, h, 1, 0.25f);
    for (int y = 0; y < h; ++y) {
        p.weights.at(19, y, 0) = 0.0f;
        p.kind.at(0, y) = kDirichlet;
        p.values.at(0, y) = 1.0f;
        p.kind.at(w - 1, y) = kDirichlet;
        p.values.at(w - 1, y) = 3.0f;
    }
    for (int x = 0; x < w; ++x) p.kind.at(x, 20) = kOutside;  // rows 21.. : own component (with cuts)
    for (int y = 21; y < h; ++y) {
        p.kind.at(0, y) = kFree;
        p.kind.at(w - 1, y) = kFree;
    }
    const auto mg = ops::solve_laplace_gpu(p, {.initial = &initial}, context());
    EXPECT_TRUE(mg.report.converged);
    EXPECT_EQ(mg.report.gauge_components, 2);  // rows 21.. split by the cut at x = 19
    for (int y = 0; y < 20; ++y) {
        EXPECT_NEAR(mg.solution.at(5, y), 1.0f, 1e-4f);
        EXPECT_NEAR(mg.solution.at(30, y), 3.0f, 1e-4f);
    }
    for (int y = 21; y < h; ++y) EXPECT_NEAR(mg.solution.at(7, y), 0.25f, 1e-5f);
    for (int x = 0; x < w; ++x) EXPECT_EQ(mg.solution.at(x, 20), 0.0f);
}

TEST_F(LaplaceGpu, DegenerateGrids)
{
    for (const Case& k : {Case{1, 1, 1}, Case{2, 1, 2}, Case{1, 300, 1}, Case{257, 2, 1}, Case{8, 8, 4}}) {
        SCOPED_TRACE(std::to_string(k.w) + "x" + std::to_string(k.h));
        LaplaceProblem p = ops::make_laplace_problem(k.w, k.h, k.channels);
        p.kind.data()[0] = kDirichlet;
        for (int c = 0; c < k.channels; ++c) p.values.plane(c)[0] = 2.0f + c;
        // A strip Dirichlet at one end only is ill-conditioned (error ~ N^2 x residual): ask for 1e-7.
        const auto mg = ops::solve_laplace_gpu(p, {.tolerance = 1e-7}, context());
        EXPECT_TRUE(mg.report.converged);
        for (int c = 0; c < k.channels; ++c)
            for (float v : mg.solution.plane(c)) EXPECT_NEAR(v, 2.0f + c, 1e-4f);
    }
    // Everything outside, everything Dirichlet: nothing to solve.
    LaplaceProblem p = ops::make_laplace_problem(5, 3, 1);
    std::fill(p.kind.data().begin(), p.kind.data().end(), kOutside);
    EXPECT_TRUE(ops::solve_laplace_gpu(p, {}, context()).report.converged);
}

// The device-resident solve (the render's GPU path) against the host solve of the same problem: a
// domain inside a bigger frame (box offset, sizes off the workgroup multiples), weights from a device
// image while the host problem only marks the edges, outside pixels of the solution image left as
// they were, a 3-channel solve into a 4-channel image, a warm start from a device image, and a
// Dirichlet-only problem.
TEST_F(LaplaceGpu, DeviceResidentSolveMatchesTheHostSolve)
{
    const int w = 173, h = 131;
    const LaplaceProblem inner = cartoon_problem(101, 77, 3, 5);
    LaplaceProblem p = ops::make_laplace_problem(w, h, 3);
    std::fill(p.kind.data().begin(), p.kind.data().end(), kOutside);
    p.weights = ImageF(w, h, 2, 0.0f);
    p.rhs = ImageF(w, h, 3, 0.0f);
    const int ox = 37, oy = 29;
    for (int y = 0; y < inner.height(); ++y)
        for (int x = 0; x < inner.width(); ++x) {
            p.kind.at(ox + x, oy + y) = inner.kind.at(x, y);
            for (int c = 0; c < 2; ++c)
                p.weights.at(ox + x, oy + y, c) =
                    (c == 0 ? x + 1 < inner.width() : y + 1 < inner.height()) ? inner.weights.at(x, y, c) : 0.0f;
            for (int c = 0; c < 3; ++c) {
                p.values.at(ox + x, oy + y, c) = inner.values.at(x, y, c);
                p.rhs.at(ox + x, oy + y, c) = inner.rhs.at(x, y, c);
            }
        }
    const auto host = ops::solve_laplace(p, {}, ops::Exec::gpu(context()));
    ASSERT_TRUE(host.report.converged);

    LaplaceProblem pattern = p;  // the host side only knows which edges exist
    for (float& v : pattern.weights.data()) v = v > 0.0f ? 1.0f : 0.0f;
    gpu::GpuImage weights(context(), w, h, 2), solution(context(), w, h, 4);
    ImageF sentinel(w, h, 4, -7.0f);
    auto rec = std::make_unique<gpu::Recorder>(context());
    gpu::upload(*rec, weights, p.weights);
    gpu::upload(*rec, solution, sentinel);
    const ops::LaplaceReport report = ops::solve_laplace_gpu(pattern, {}, *rec, {&weights, nullptr, &solution});
    ImageF got;
    gpu::download(*rec, solution, got);
    rec->submit();
    EXPECT_TRUE(report.converged);
    EXPECT_EQ(report.gauge_components, host.report.gauge_components);
    EXPECT_LE(range_error(p, got, host.solution), 1e-4);
    for (std::size_t i = 0; i < p.kind.plane_size(); ++i) {
        if (p.kind.data()[i] == kOutside) {
            for (int c = 0; c < 4; ++c) ASSERT_EQ(got.plane(c)[i], -7.0f) << "outside pixel " << i;
        }
        ASSERT_EQ(got.plane(3)[i], -7.0f) << "channel 3 is not the problem's";
    }

    // Warm start from the device image of the solution: converged at once, same answer.
    gpu::GpuImage initial(context(), w, h, 3);
    rec = std::make_unique<gpu::Recorder>(context());
    gpu::upload(*rec, initial, host.solution);
    const ops::LaplaceReport warm = ops::solve_laplace_gpu(pattern, {}, *rec, {&weights, &initial, &solution});
    gpu::download(*rec, solution, got);
    rec->submit();
    EXPECT_LE(warm.iterations, 1);
    EXPECT_LE(range_error(p, got, host.solution), 1e-4);

    // Dirichlet pixels only: their values land, nothing else changes.
    LaplaceProblem only = ops::make_laplace_problem(w, h, 1);
    std::fill(only.kind.data().begin(), only.kind.data().end(), kOutside);
    only.kind.at(50, 60) = kDirichlet;
    only.values.at(50, 60) = 4.5f;
    gpu::GpuImage one(context(), w, h, 1);
    rec = std::make_unique<gpu::Recorder>(context());
    gpu::upload(*rec, one, ImageF(w, h, 1, 1.0f));
    EXPECT_TRUE(ops::solve_laplace_gpu(only, {}, *rec, {nullptr, nullptr, &one}).converged);
    gpu::download(*rec, one, got);
    rec->submit();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) ASSERT_EQ(got.at(x, y), x == 50 && y == 60 ? 4.5f : 1.0f);
    // Refused: a solution image of the wrong size, weights with one channel.
    gpu::GpuImage small(context(), w - 1, h, 4);
    rec = std::make_unique<gpu::Recorder>(context());
    EXPECT_THROW(ops::solve_laplace_gpu(pattern, {}, *rec, {&weights, nullptr, &small}), InvalidArgument);
    EXPECT_THROW(ops::solve_laplace_gpu(pattern, {}, *rec, {&one, nullptr, &solution}), InvalidArgument);
}

// A problem built on the device (ops::LaplaceDeviceProblem: kinds, weights and values in device
// buffers, gauged already) against Eigen's direct solve of the same gauged problem (range error 1e-4 at
// tolerance 1e-5): solved checking back, and deferred into the caller's one submit, whose report
// arrives with that submit. A budget too small for the tolerance is reported as not converged, with
// its residual, never as converged; a problem of Dirichlet pixels only writes their values.
TEST_F(LaplaceGpu, DeviceProblemSolvesInTheCallersOneSubmit)
{
    const int w = 149, h = 97;
    LaplaceProblem p = cartoon_problem(w, h, 2, 7);
    p.rhs = ImageF();  // device problems are Laplace problems
    const ops::GaugedProblem gauged = ops::apply_gauge(p, nullptr);
    ASSERT_GE(gauged.gauge_components, 1);
    const auto reference = ops::solve_laplace_cpu(gauged.problem, {});
    const auto usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    gpu::Buffer kinds(context(), (p.kind.plane_size() + 3) / 4 * 4, usage, gpu::MemoryUsage::device_local);
    gpu::GpuImage weights(context(), w, h, 2), values(context(), w, h, 2), solution(context(), w, h, 2);
    const ops::LaplaceDeviceProblem device{w, h, 2, &kinds, &weights, &values, 0, 0, w, h, 0};
    auto upload = [&](gpu::Recorder& rec, const LaplaceProblem& q) {
        rec.upload(kinds, std::as_bytes(q.kind.data()));
        gpu::upload(rec, weights, q.weights);
        gpu::upload(rec, values, q.values);
    };
    ops::LaplaceGpuCache cache;
    {  // checking back
        gpu::Recorder rec(context());
        upload(rec, gauged.problem);
        const ops::LaplaceReport r = ops::solve_laplace_gpu(device, {}, rec, {nullptr, nullptr, &solution, &cache});
        ImageF got;
        gpu::download(rec, solution, got);
        rec.submit();
        EXPECT_TRUE(r.converged);
        EXPECT_EQ(r.free_pixels, -1);
        EXPECT_GT(rec.submits(), 1u);
        EXPECT_LE(range_error(p, got, reference.solution), 1e-4);
    }
    for (const bool cached : {false, true}) {  // deferred, on a fresh hierarchy and on the cached one
        SCOPED_TRACE(cached ? "cached" : "fresh");
        ops::LaplaceGpuCache fresh;
        gpu::Recorder rec(context());
        upload(rec, gauged.problem);
        ops::LaplaceReport late;
        const ops::LaplaceReport now =
            ops::solve_laplace_gpu(device, {}, rec, {nullptr, nullptr, &solution, cached ? &cache : &fresh, 0, &late});
        EXPECT_EQ(now.iterations, -1);  // known after the submit
        ImageF got;
        gpu::download(rec, solution, got);
        rec.submit();
        EXPECT_EQ(rec.submits(), 1u);
        EXPECT_TRUE(late.converged);
        EXPECT_GE(late.iterations, 1);
        EXPECT_LE(late.relative_residual, 1e-5);
        EXPECT_LE(range_error(p, got, reference.solution), 1e-4);
    }
    {  // a budget of one iteration: not converged, and says so
        ops::LaplaceParams one;
        one.max_iterations = 1;
        ops::LaplaceGpuCache fresh;
        gpu::Recorder rec(context());
        upload(rec, gauged.problem);
        ops::LaplaceReport late;
        (void)ops::solve_laplace_gpu(device, one, rec, {nullptr, nullptr, &solution, &fresh, 0, &late});
        rec.submit();
        EXPECT_FALSE(late.converged);
        EXPECT_GT(late.relative_residual, 1e-5);
        EXPECT_EQ(late.iterations, 1);
    }
    {  // Dirichlet pixels only
        LaplaceProblem only = gauged.problem;
        for (auto& k : only.kind.data()) k = k == kOutside ? kOutside : kDirichlet;
        gpu::Recorder rec(context());
        upload(rec, only);
        ops::LaplaceReport late;
        (void)ops::solve_laplace_gpu(device, {}, rec, {nullptr, nullptr, &solution, nullptr, 0, &late});
        ImageF got;
        gpu::download(rec, solution, got);
        rec.submit();
        EXPECT_TRUE(late.converged);
        for (int c = 0; c < 2; ++c)
            for (std::size_t i = 0; i < only.kind.plane_size(); ++i)
                if (only.kind.data()[i] == kDirichlet) {
                    ASSERT_EQ(got.plane(c)[i], only.values.plane(c)[i]) << i;
                }
    }
}

TEST_F(LaplaceGpu, TightToleranceWithoutFloat64IsRefusedOrMet)
{
    const LaplaceProblem p = cartoon_problem(40, 30, 1, 2);
    if (context().caps().shader_float64) {
        EXPECT_TRUE(ops::solve_laplace_gpu(p, {.tolerance = 1e-7}, context()).report.converged);
    } else {
        EXPECT_THROW(ops::solve_laplace_gpu(p, {.tolerance = 1e-7}, context()), InvalidArgument);
    }
}

TEST(LaplaceCg, MatchesDirectOnCartoonDomain)
{
    const LaplaceProblem p = cartoon_problem(333, 257, 2, 4);
    const auto direct = ops::solve_laplace_cpu(p, {.method = LaplaceMethod::direct});
    const auto cg = ops::solve_laplace_cpu(p, {.method = LaplaceMethod::cg, .tolerance = 1e-8});
    EXPECT_TRUE(cg.report.converged);
    EXPECT_LE(range_error(p, cg.solution, direct.solution), 1e-4);
}

}  // namespace
}  // namespace celkit::test
