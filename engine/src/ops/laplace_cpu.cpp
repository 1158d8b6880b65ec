// CPU reference of the Laplace/Poisson solve (ops/laplace.hpp): apply the gauge, number the free pixels in
// scan order, assemble the SPD system A f = c (Dirichlet values and anchors moved to c) with Eigen, and
// solve it with SimplicialLDLT (direct, the reference), ConjugateGradient (cg) or damped Jacobi (jacobi,
// the slow baseline the GPU also runs). Everything is fp64 until the solution is stored as floats.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "celkit/ops/laplace.hpp"
#include "laplace_grid.hpp"

namespace celkit::ops {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices
using Index = SparseMatrix::StorageIndex;

void check_params(const LaplaceParams& params)
{
    if (!(params.tolerance >= 0.0) || !std::isfinite(params.tolerance))
        throw InvalidArgument("laplace params: tolerance must be a finite number >= 0 (got " +
                              std::to_string(params.tolerance) + ")");
    if (params.max_iterations < 0)
        throw InvalidArgument("laplace params: max_iterations must be >= 0, 0 = the method's default (got " +
                              std::to_string(params.max_iterations) + ")");
    if (params.method == LaplaceMethod::jacobi && !(params.jacobi_omega > 0.0f && params.jacobi_omega <= 1.0f))
        throw InvalidArgument("laplace params: jacobi_omega must be in (0, 1] (got " +
                              std::to_string(params.jacobi_omega) + ")");
}

// The assembled system over the free pixels (numbered in scan order).
struct System {
    std::vector<Index> number;       // per pixel: its unknown, or -1 for Dirichlet and outside pixels
    std::vector<std::size_t> pixel;  // per unknown: its pixel
    SparseMatrix a;
    Eigen::MatrixXd c;  // one column per channel
};

System assemble(const LaplaceProblem& g, std::size_t free_pixels)
{
    const detail::LaplaceGrid grid(g);
    const std::size_t n = grid.size();
    if (free_pixels > static_cast<std::size_t>(std::numeric_limits<Index>::max() / 5))
        throw InvalidArgument("laplace problem: too many free pixels for the CPU solver (" +
                              std::to_string(free_pixels) + ")");
    System s;
    s.number.assign(n, -1);
    s.pixel.reserve(free_pixels);
    for (std::size_t i = 0; i < n; ++i)
        if (grid.kind(i) == PixelKind::free) {
            s.number[i] = static_cast<Index>(s.pixel.size());
            s.pixel.push_back(i);
        }

    const int channels = g.channels();
    const auto unknowns = static_cast<Eigen::Index>(free_pixels);
    std::vector<Eigen::Triplet<double, Index>> entries;
    entries.reserve(free_pixels * 5);
    s.c.resize(unknowns, channels);
    for (Eigen::Index k = 0; k < unknowns; ++k) {
        const std::size_t i = s.pixel[static_cast<std::size_t>(k)];
        const auto row = static_cast<Index>(k);
        double diagonal = 0.0;
        for (int ch = 0; ch < channels; ++ch)
            s.c(k, ch) = g.rhs.empty() ? 0.0 : -static_cast<double>(g.rhs.plane(ch)[i]);
        grid.for_each_edge(i, [&](std::size_t j, double w) {
            diagonal += w;
            if (grid.kind(j) == PixelKind::free) {
                if (w != 0.0) entries.emplace_back(row, s.number[j], -w);
            } else {  // Dirichlet neighbour: its value moves to the right-hand side
                for (int ch = 0; ch < channels; ++ch) s.c(k, ch) += w * static_cast<double>(g.values.plane(ch)[j]);
            }
        });
        entries.emplace_back(row, row, diagonal);
    }
    s.a.resize(unknowns, unknowns);
    s.a.setFromTriplets(entries.begin(), entries.end());
    return s;
}

// Per-channel ||c - A x|| / ||c|| (||c - A x|| when c = 0), recomputed from scratch, max over channels.
double max_relative_residual(const System& s, const Eigen::MatrixXd& x)
{
    const Eigen::MatrixXd r = s.c - s.a * x;
    double worst = 0.0;
    for (Eigen::Index ch = 0; ch < x.cols(); ++ch) {
        const double cn = s.c.col(ch).norm(), rn = r.col(ch).norm();
        worst = std::max(worst, cn > 0.0 ? rn / cn : rn);
    }
    return worst;
}

// Damped Jacobi x += omega D^-1 (c - A x), every channel at once, until the relative residual of each
// channel is <= tolerance or max_iterations updates were made.
int solve_jacobi(const System& s, Eigen::MatrixXd& x, double tolerance, int max_iterations, double omega)
{
    const Eigen::VectorXd inverse_diagonal = s.a.diagonal().cwiseInverse();
    Eigen::VectorXd c_norm(x.cols());
    for (Eigen::Index ch = 0; ch < x.cols(); ++ch) c_norm(ch) = s.c.col(ch).norm();
    Eigen::MatrixXd r(x.rows(), x.cols());
    for (int iteration = 0;; ++iteration) {
        r.noalias() = s.c - s.a * x;
        bool done = true;
        for (Eigen::Index ch = 0; ch < x.cols(); ++ch) {
            const double rn = r.col(ch).norm();
            done = done && (c_norm(ch) > 0.0 ? rn / c_norm(ch) : rn) <= tolerance;
        }
        if (done || iteration == max_iterations) return iteration;
        x.noalias() += omega * (inverse_diagonal.asDiagonal() * r);
    }
}

}  // namespace

LaplaceResult solve_laplace_cpu(const LaplaceProblem& problem, const LaplaceParams& params)
{
    check_params(params);
    const GaugedProblem gauged = apply_gauge(problem, params.initial);  // validates problem and initial
    const LaplaceProblem& g = gauged.problem;
    const detail::LaplaceGrid grid(g);
    const int channels = g.channels();

    LaplaceResult result;
    LaplaceReport& report = result.report;
    report.method = params.method == LaplaceMethod::multigrid ? LaplaceMethod::direct : params.method;
    report.free_pixels = gauged.free_pixels;
    report.gauge_components = gauged.gauge_components;

    // Dirichlet pixels (anchors included) keep their values, outside pixels are 0.
    result.solution = ImageF(g.width(), g.height(), channels, 0.0f);
    for (int ch = 0; ch < channels; ++ch) {
        const std::span<const float> values = g.values.plane(ch);
        const std::span<float> out = result.solution.plane(ch);
        for (std::size_t i = 0; i < grid.size(); ++i)
            if (grid.kind(i) == PixelKind::dirichlet) out[i] = values[i];
    }
    if (gauged.free_pixels == 0) {
        report.converged = true;
        return result;
    }

    const System s = assemble(g, static_cast<std::size_t>(gauged.free_pixels));
    const auto unknowns = s.a.rows();
    // Start of the iterative methods: the warm start where given, else 0.
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(unknowns, channels);
    if (params.initial && report.method != LaplaceMethod::direct)
        for (int ch = 0; ch < channels; ++ch)
            for (Eigen::Index k = 0; k < unknowns; ++k)
                x(k, ch) = params.initial->plane(ch)[s.pixel[static_cast<std::size_t>(k)]];

    switch (report.method) {
        case LaplaceMethod::direct:
        case LaplaceMethod::multigrid: {
            const Eigen::SimplicialLDLT<SparseMatrix> ldlt(s.a);
            if (ldlt.info() != Eigen::Success)
                throw Error("laplace direct solve: the LDLT factorisation failed (" +
                            std::to_string(gauged.free_pixels) + " free pixels)");
            x = ldlt.solve(s.c);
            break;
        }
        case LaplaceMethod::cg: {
            Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper> cg;
            cg.setTolerance(params.tolerance);
            cg.setMaxIterations(params.max_iterations > 0 ? params.max_iterations : 5000);
            cg.compute(s.a);
            for (int ch = 0; ch < channels; ++ch) {
                const Eigen::VectorXd guess = x.col(ch);
                x.col(ch) = cg.solveWithGuess(s.c.col(ch), guess);
                report.iterations = std::max(report.iterations, static_cast<int>(cg.iterations()));
            }
            break;
        }
        case LaplaceMethod::jacobi:
            report.iterations =
                solve_jacobi(s, x, params.tolerance, params.max_iterations > 0 ? params.max_iterations : 20000,
                             static_cast<double>(params.jacobi_omega));
            break;
    }
    if (!x.allFinite())
        throw Error("laplace solve: the " + std::string(laplace_method_name(report.method)) +
                    " solution is not finite");

    // The residual of the fp64 solution; storing it as floats adds rounding of about 1e-7 of each value.
    report.relative_residual = max_relative_residual(s, x);
    report.converged = report.method == LaplaceMethod::direct || report.relative_residual <= params.tolerance;
    for (int ch = 0; ch < channels; ++ch) {
        const std::span<float> out = result.solution.plane(ch);
        for (Eigen::Index k = 0; k < unknowns; ++k)
            out[s.pixel[static_cast<std::size_t>(k)]] = static_cast<float>(x(k, ch));
    }
    return result;
}

}  // namespace celkit::ops
