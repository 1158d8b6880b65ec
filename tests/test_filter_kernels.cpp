// The sampled kernels shared by both backends: normalisation, moments, radius and sigma validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "celkit/core/error.hpp"
#include "celkit/ops/filter_kernels.hpp"

namespace celkit::ops {
namespace {

class Sigmas : public ::testing::TestWithParam<float> {};

TEST_P(Sigmas, GaussianWeightsSumToOneAndAreSymmetric)
{
    const float sigma = GetParam();
    const std::vector<float> g = gaussian_weights(sigma);
    const int r = filter_radius(sigma);
    EXPECT_EQ(r, static_cast<int>(std::ceil(3.0 * sigma)));
    ASSERT_EQ(g.size(), static_cast<std::size_t>(2 * r + 1));
    EXPECT_NEAR(std::accumulate(g.begin(), g.end(), 0.0), 1.0, 1e-6);
    for (int k = 0; k <= r; ++k) EXPECT_EQ(g[r + k], g[r - k]);
    for (int k = 0; k < r; ++k) EXPECT_GT(g[r + k], g[r + k + 1]);  // decreasing away from the centre
}

TEST_P(Sigmas, LogSecondDerivativeMoments)
{
    const float sigma = GetParam();
    const LogWeights w = log_weights(sigma);
    const int r = static_cast<int>(w.second.size() / 2);
    double m0 = 0.0, m1 = 0.0, m2 = 0.0;
    for (int k = -r; k <= r; ++k) {
        m0 += w.second[k + r];
        m1 += k * double(w.second[k + r]);
        m2 += double(k) * k * w.second[k + r];
    }
    const double s2 = double(sigma) * sigma;
    EXPECT_NEAR(m0, 0.0, 1e-6 * std::max(1.0, s2));    // constant -> 0
    EXPECT_NEAR(m1, 0.0, 1e-6 * std::max(1.0, s2));    // odd moment vanishes (symmetric)
    EXPECT_NEAR(m2 / 2.0, -s2, 1e-5 * std::max(1.0, s2));  // x^2 -> -2 sigma^2 after the sigma^2 scaling
    EXPECT_EQ(r, log_radius(sigma));
    EXPECT_EQ(r, static_cast<int>(std::ceil(4.0 * sigma)));
    EXPECT_GT(w.second[r], 0.0f);  // Mexican-hat sign: -sigma^2 g'' has a positive centre
}

INSTANTIATE_TEST_SUITE_P(Range, Sigmas, ::testing::Values(0.1f, 0.5f, 1.0f, 1.7f, 3.0f, 12.5f, 100.0f));

TEST(CheckSigma, RejectsNonPositiveNonFiniteAndAbsurd)
{
    for (float bad : {0.0f, -1.0f, 0.05f, 100.5f, 1e9f, std::numeric_limits<float>::quiet_NaN(),
                      std::numeric_limits<float>::infinity()})
        EXPECT_THROW(check_sigma(bad), InvalidArgument) << bad;
    EXPECT_NO_THROW(check_sigma(0.1f));
    EXPECT_NO_THROW(check_sigma(100.0f));
}

}  // namespace
}  // namespace celkit::ops
