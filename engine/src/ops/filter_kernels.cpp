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
    if (!(sigma >= kMinSigma && std::isfinite(sigma))) check_sigma(sigma);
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

}  // namespace celkit::ops
