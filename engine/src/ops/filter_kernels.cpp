// Gaussian and LoG kernel weights (see filter_kernels.hpp), computed in double then rounded once.
#include "celkit/ops/filter_kernels.hpp"

#include <cmath>
#include <sstream>

#include "celkit/core/error.hpp"

namespace celkit::ops {

void check_sigma(float sigma)
{
    if (!(sigma >= kMinSigma && sigma <= kMaxSigma)) {
        std::ostringstream msg;
        msg << "sigma must be between " << kMinSigma << " and " << kMaxSigma << " pixels (got " << sigma << ")";
        throw InvalidArgument(msg.str());
    }
}

int filter_radius(float sigma)
{
    // Internal sizes may exceed kMaxSigma (the 4x LoG filters with 4 sigma dense pixels), not go below.
    // Internal sizes reach 4 kMaxSigma (4x grid), never more: beyond, ceil(3 sigma) would overflow.
    if (!(sigma >= kMinSigma && sigma <= 4.0f * kMaxSigma)) check_sigma(sigma);
    return static_cast<int>(std::ceil(3.0 * static_cast<double>(sigma)));
}

namespace {

std::vector<double> gaussian_double(float sigma, int r)
{
    const double s = sigma;
    std::vector<double> g(2 * r + 1);
    double sum = 0.0;
    for (int k = -r; k <= r; ++k) sum += g[k + r] = std::exp(-double(k) * k / (2.0 * s * s));
    for (double& v : g) v /= sum;
    return g;
}

}  // namespace

std::vector<float> gaussian_weights(float sigma)
{
    const std::vector<double> g = gaussian_double(sigma, filter_radius(sigma));
    return {g.begin(), g.end()};
}

int log_radius(float sigma)
{
    filter_radius(sigma);  // same validation
    return static_cast<int>(std::ceil(4.0 * static_cast<double>(sigma)));
}

LogWeights log_weights(float sigma)
{
    const std::vector<double> g = gaussian_double(sigma, log_radius(sigma));
    const int r = static_cast<int>(g.size() / 2);
    double m2 = 0.0, m4 = 0.0;
    for (int k = -r; k <= r; ++k) {
        m2 += double(k) * k * g[k + r];
        m4 += double(k) * k * k * k * g[k + r];
    }
    const double a = 2.0 / (m4 - m2 * m2);  // m4 - m2^2 > 0 for sigma >= kMinSigma
    const double scale = -double(sigma) * sigma;
    LogWeights w;
    w.smooth.assign(g.begin(), g.end());
    w.second.resize(g.size());
    for (int k = -r; k <= r; ++k) w.second[k + r] = static_cast<float>(scale * a * (double(k) * k - m2) * g[k + r]);
    return w;
}

Polyphase4 polyphase4(const std::vector<float>& dense_kernel)
{
    const int r = static_cast<int>(dense_kernel.size() / 2);
    // Dense sample X reads I at floor(u) and floor(u) + 1 with u = (X + 0.5) / 4 - 0.5 (fractions 1/8,
    // 3/8, 5/8, 7/8: never exactly on an input sample).
    auto left = [](int dense) { return static_cast<int>(std::floor((dense + 0.5) / 4.0 - 0.5)); };
    Polyphase4 p;
    p.lo = left(-r);
    p.hi = left(3 + r) + 1;
    std::vector<double> acc(static_cast<std::size_t>(4 * p.count()), 0.0);
    for (int s = 0; s < 4; ++s)
        for (int o = -r; o <= r; ++o) {
            const double u = (s + o + 0.5) / 4.0 - 0.5;
            const int x0 = left(s + o);
            const double f = u - x0, c = dense_kernel[o + r];
            acc[s * p.count() + x0 - p.lo] += c * (1.0 - f);
            acc[s * p.count() + x0 + 1 - p.lo] += c * f;
        }
    p.taps.assign(acc.begin(), acc.end());
    return p;
}

}  // namespace celkit::ops
