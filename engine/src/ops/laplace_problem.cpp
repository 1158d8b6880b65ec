// Laplace/Poisson problems shared by both backends: construction, validation, method names, the gauge
// (anchors for components without Dirichlet data, right-hand side projected onto the range of A) and the
// fp64 residual of a solution. The equations and the residual are defined in ops/laplace.hpp.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "celkit/ops/components.hpp"
#include "celkit/ops/laplace.hpp"
#include "laplace_grid.hpp"

namespace celkit::ops {

namespace {

std::string shape_text(const ImageF& image)
{
    if (image.empty()) return "empty";
    return std::to_string(image.channels()) + " channels of " + std::to_string(image.width()) + "x" +
           std::to_string(image.height());
}

std::string at_text(int x, int y)
{
    return "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

std::string number_text(float v)
{
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string s = std::to_string(v);  // "%f": trim the trailing zeros
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
}

constexpr float kMaxWeight = 65504.0f;  // the largest fp16 value

// Every sample finite (and a weight in [0, 65504]); the message names the field, channel and pixel.
void check_samples(const ImageF& image, const char* field, bool weight)
{
    for (int c = 0; c < image.channels(); ++c)
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) {
                const float v = image.at(x, y, c);
                const char* what = !std::isfinite(v)          ? "is not finite"
                                   : weight && v < 0.0f       ? "is negative"
                                   : weight && v > kMaxWeight ? "is above 65504 (weights are stored as fp16)"
                                                              : nullptr;
                if (what)
                    throw InvalidArgument(std::string("laplace problem: ") + field + " channel " + std::to_string(c) +
                                          " at " + at_text(x, y) + " " + what + " (" + number_text(v) + ")");
            }
}

void check_initial(const LaplaceProblem& problem, const ImageF& initial)
{
    if (initial.width() != problem.width() || initial.height() != problem.height() ||
        initial.channels() != problem.channels())
        throw InvalidArgument("laplace params: initial must be " + shape_text(problem.values) + " like values (got " +
                              shape_text(initial) + ")");
    for (int c = 0; c < initial.channels(); ++c)
        for (int y = 0; y < initial.height(); ++y)
            for (int x = 0; x < initial.width(); ++x)
                if (!std::isfinite(initial.at(x, y, c)))
                    throw InvalidArgument("laplace params: initial channel " + std::to_string(c) + " at " +
                                          at_text(x, y) + " is not finite (" + number_text(initial.at(x, y, c)) + ")");
}

}  // namespace

float quantize_weight(float w)
{
    if (!(w > 0.0f)) return w;
    // fp16 keeps 11 significant bits down to 2^-14 and a spacing of 2^-24 below (subnormals).
    int e = 0;
    (void)std::frexp(w, &e);  // w = m 2^e, m in [0.5, 1)
    const float spacing = std::ldexp(1.0f, std::max(e - 11, -24));
    return std::nearbyint(w / spacing) * spacing;  // round half to even (the default rounding mode)
}

LaplaceProblem membrane_problem(const ImageF& image)
{
    if (image.channels() != 2 && image.channels() != 4)
        throw InvalidArgument("the image has no alpha channel (" + std::to_string(image.channels()) +
                              " channels): diffuse fills the pixels whose alpha is below 1");
    const int w = image.width(), h = image.height();
    const int alpha = image.channels() - 1;
    LaplaceProblem p;
    p.kind = ImageU8(w, h, 1);
    p.values = ImageF(w, h, 3);
    bool any_known = false;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool known = image.at(x, y, alpha) >= 1.0f;
            any_known = any_known || known;
            p.kind.at(x, y) = static_cast<std::uint8_t>(known ? PixelKind::dirichlet : PixelKind::free);
            for (int c = 0; c < 3; ++c) p.values.at(x, y, c) = known ? image.at(x, y, alpha == 1 ? 0 : c) : 0.0f;
        }
    if (!any_known) throw InvalidArgument("no known pixel (alpha 1, 255 in 8 bits) to fill from");
    return p;
}

LaplaceProblem make_laplace_problem(int width, int height, int channels)
{
    LaplaceProblem p;
    p.kind = ImageU8(width, height, 1, static_cast<std::uint8_t>(PixelKind::free));
    p.weights = ImageF(width, height, 2, 1.0f);
    p.values = ImageF(width, height, channels, 0.0f);
    return p;
}

void validate(const LaplaceProblem& problem)
{
    const ImageU8& kind = problem.kind;
    if (kind.empty()) throw InvalidArgument("laplace problem: kind is empty (it defines the grid size)");
    const int w = kind.width(), h = kind.height();
    const std::string grid = std::to_string(w) + "x" + std::to_string(h);
    if (kind.channels() != 1)
        throw InvalidArgument("laplace problem: kind must have 1 channel (got " + std::to_string(kind.channels()) +
                              ")");
    if (problem.values.empty() || problem.values.width() != w || problem.values.height() != h)
        throw InvalidArgument("laplace problem: values must be 1-4 channels of " + grid + " (got " +
                              shape_text(problem.values) + ")");
    if (!problem.weights.empty() &&
        (problem.weights.channels() != 2 || problem.weights.width() != w || problem.weights.height() != h))
        throw InvalidArgument("laplace problem: weights must be 2 channels of " + grid + " (got " +
                              shape_text(problem.weights) + ")");
    if (!problem.rhs.empty() &&
        (problem.rhs.channels() != problem.values.channels() || problem.rhs.width() != w || problem.rhs.height() != h))
        throw InvalidArgument("laplace problem: rhs must be empty or " + shape_text(problem.values) +
                              " like values (got " + shape_text(problem.rhs) + ")");
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (kind.at(x, y) > static_cast<std::uint8_t>(PixelKind::dirichlet))
                throw InvalidArgument("laplace problem: kind at " + at_text(x, y) + " is " +
                                      std::to_string(kind.at(x, y)) + " (valid: 0 outside, 1 free, 2 dirichlet)");
    check_samples(problem.weights, "weights", true);
    check_samples(problem.values, "values", false);
    check_samples(problem.rhs, "rhs", false);
}

LaplaceMethod parse_laplace_method(const std::string& name)
{
    for (LaplaceMethod m : {LaplaceMethod::direct, LaplaceMethod::cg, LaplaceMethod::multigrid, LaplaceMethod::jacobi})
        if (name == laplace_method_name(m)) return m;
    throw InvalidArgument("laplace method '" + name + "' is unknown (valid: direct, cg, multigrid, jacobi)");
}

const char* laplace_method_name(LaplaceMethod method)
{
    switch (method) {
        case LaplaceMethod::direct:
            return "direct";
        case LaplaceMethod::cg:
            return "cg";
        case LaplaceMethod::multigrid:
            return "multigrid";
        case LaplaceMethod::jacobi:
            return "jacobi";
    }
    return "unknown";
}

GaugedProblem apply_gauge(const LaplaceProblem& problem, const ImageF* initial)
{
    validate(problem);
    if (initial) check_initial(problem, *initial);

    GaugedProblem out{problem, 0, 0};
    LaplaceProblem& g = out.problem;
    for (float& w : g.weights.data()) w = quantize_weight(w);
    const detail::LaplaceGrid grid(g);
    const std::size_t n = grid.size();
    const int channels = g.channels();

    // Components of the pixels coupled by edges of positive weight; a component's anchor is its first
    // pixel in scan order.
    const ops::Components comp = ops::components4(
        g.width(), g.height(), [&](std::size_t i) { return grid.kind(i) != PixelKind::outside; },
        [&](std::size_t a, std::size_t b) { return grid.weight(a, b) > 0.0; });
    const auto count = static_cast<std::size_t>(comp.count());
    std::vector<std::uint8_t> has_dirichlet(count, 0);
    std::vector<std::size_t> size(count, 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (comp.id[i] < 0) continue;
        const auto k = static_cast<std::size_t>(comp.id[i]);
        ++size[k];
        if (grid.kind(i) == PixelKind::dirichlet) has_dirichlet[k] = 1;
    }
    // In a component without Dirichlet pixels every member is free: project b onto sum(b) = 0 over it
    // (mean taken before the anchor turns Dirichlet, so it includes the anchor), then anchor it.
    if (!g.rhs.empty())
        for (int c = 0; c < channels; ++c) {
            const std::span<float> b = g.rhs.plane(c);
            std::vector<double> sum(count, 0.0);
            for (std::size_t i = 0; i < n; ++i)
                if (comp.id[i] >= 0) sum[static_cast<std::size_t>(comp.id[i])] += b[i];
            for (std::size_t i = 0; i < n; ++i) {
                if (comp.id[i] < 0) continue;
                const auto k = static_cast<std::size_t>(comp.id[i]);
                const double m = sum[k] / static_cast<double>(size[k]);
                if (!has_dirichlet[k] && m != 0.0) b[i] = static_cast<float>(static_cast<double>(b[i]) - m);
            }
        }
    for (std::size_t k = 0; k < count; ++k) {
        if (has_dirichlet[k]) continue;
        const std::size_t anchor = comp.first[k];
        g.kind.data()[anchor] = static_cast<std::uint8_t>(PixelKind::dirichlet);
        for (int c = 0; c < channels; ++c) g.values.plane(c)[anchor] = initial ? initial->plane(c)[anchor] : 0.0f;
        ++out.gauge_components;
    }
    for (std::size_t i = 0; i < n; ++i)
        if (grid.kind(i) == PixelKind::free) ++out.free_pixels;
    return out;
}

std::vector<double> relative_residuals(const LaplaceProblem& gauged, const ImageF& solution)
{
    validate(gauged);
    if (solution.width() != gauged.width() || solution.height() != gauged.height() ||
        solution.channels() != gauged.channels())
        throw InvalidArgument("relative_residuals: solution must be " + shape_text(gauged.values) +
                              " like values (got " + shape_text(solution) + ")");
    const detail::LaplaceGrid grid(gauged);
    const int channels = gauged.channels();
    std::vector<double> result(static_cast<std::size_t>(channels), 0.0);
    for (int c = 0; c < channels; ++c) {
        const std::span<const float> f = solution.plane(c);
        const std::span<const float> g = gauged.values.plane(c);
        const std::span<const float> b = gauged.rhs.empty() ? std::span<const float>{} : gauged.rhs.plane(c);
        double r2 = 0.0, c2 = 0.0;
        for (std::size_t i = 0; i < grid.size(); ++i) {
            if (grid.kind(i) != PixelKind::free) continue;
            const double bi = b.empty() ? 0.0 : static_cast<double>(b[i]);
            const double fi = f[i];
            // r_i = b_i - sum_j w_ij (f_j - f_i) (= -(c - A f)_i), c_i = -b_i + sum_{j Dirichlet} w_ij g_j
            double flux = 0.0, ci = -bi;
            grid.for_each_edge(i, [&](std::size_t j, double w) {
                const bool dirichlet = grid.kind(j) == PixelKind::dirichlet;
                const double fj = dirichlet ? static_cast<double>(g[j]) : static_cast<double>(f[j]);
                flux += w * (fj - fi);
                if (dirichlet) ci += w * fj;
            });
            const double ri = bi - flux;
            r2 += ri * ri;
            c2 += ci * ci;
        }
        result[static_cast<std::size_t>(c)] = c2 > 0.0 ? std::sqrt(r2) / std::sqrt(c2) : std::sqrt(r2);
    }
    return result;
}

namespace {

ImageF crop(const ImageF& image, int x0, int y0, int w, int h)
{
    if (image.empty()) return {};
    ImageF out(w, h, image.channels());
    for (int c = 0; c < image.channels(); ++c)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) out.at(x, y, c) = image.at(x0 + x, y0 + y, c);
    return out;
}

LaplaceResult solve_on(const LaplaceProblem& problem, const LaplaceParams& params, const Exec& exec)
{
    if (exec.backend == Backend::gpu) {
        if (!exec.context) throw InvalidArgument("solve_laplace: the gpu backend needs a context (Exec::gpu)");
        return solve_laplace_gpu(problem, params, *exec.context, exec.pass_times);
    }
    return solve_laplace_cpu(problem, params);
}

}  // namespace

LaplaceResult solve_laplace(const LaplaceProblem& problem, const LaplaceParams& params, const Exec& exec)
{
    validate(problem);
    // Solve on the bounding box of the non-outside pixels: a character's regions often cover a small
    // part of the frame, and the grid solver's cost is per grid cell. Row-major order (and with it the
    // gauge's anchors) is the same in the box.
    const int w = problem.width(), h = problem.height();
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (problem.kind.at(x, y) != static_cast<std::uint8_t>(PixelKind::outside))
                x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    const long long box = x1 < 0 ? 0 : static_cast<long long>(x1 - x0 + 1) * (y1 - y0 + 1);
    if (box == 0 || box * 10 > static_cast<long long>(w) * h * 9) return solve_on(problem, params, exec);
    const int bw = x1 - x0 + 1, bh = y1 - y0 + 1;
    LaplaceProblem sub;
    sub.kind = ImageU8(bw, bh, 1);
    for (int y = 0; y < bh; ++y)
        for (int x = 0; x < bw; ++x) sub.kind.at(x, y) = problem.kind.at(x0 + x, y0 + y);
    sub.weights = crop(problem.weights, x0, y0, bw, bh);
    sub.values = crop(problem.values, x0, y0, bw, bh);
    sub.rhs = crop(problem.rhs, x0, y0, bw, bh);
    const ImageF initial = params.initial ? crop(*params.initial, x0, y0, bw, bh) : ImageF();
    LaplaceParams sub_params = params;
    sub_params.initial = params.initial ? &initial : nullptr;
    LaplaceResult r = solve_on(sub, sub_params, exec);
    ImageF full(w, h, problem.channels(), 0.0f);
    for (int c = 0; c < problem.channels(); ++c)
        for (int y = 0; y < bh; ++y)
            for (int x = 0; x < bw; ++x) full.at(x0 + x, y0 + y, c) = r.solution.at(x, y, c);
    r.solution = std::move(full);
    return r;
}

}  // namespace celkit::ops
