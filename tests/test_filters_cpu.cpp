// CPU filters against independent expectations: analytic Gaussian/LoG responses of Gaussian blobs and
// lines (continuous formulas), brute-force 2D convolution, constants, linear ramps; and the fast path
// against the plain reference (gaussian_blur_reference, log_filter_reference) with every sweep table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/ops/log_filter.hpp"
#include "ops/separable_sweep.hpp"
#include "test_util.hpp"

namespace celkit::ops {
namespace {

using test::images_near;
using test::test_image;

// I(x,y) = base + amp * exp(-r^2 / (2 s^2)) around (cx, cy), sampled at pixel centres (integer coords).
ImageF blob(int w, int h, float cx, float cy, float s, float base, float amp)
{
    ImageF img(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
            img.at(x, y) = base + amp * std::exp(-r2 / (2 * s * s));
        }
    return img;
}

// Continuous results for a blob of scale s filtered at sigma: t = s^2 + sigma^2,
// G*I = base + amp s^2/t exp(-r^2/2t); -sigma^2 lap(G*I) = -sigma^2 amp s^2/t (r^2/t^2 - 2/t) exp(-r^2/2t).
double blob_blur(double r2, double s, double sigma, double base, double amp)
{
    const double t = s * s + sigma * sigma;
    return base + amp * s * s / t * std::exp(-r2 / (2 * t));
}
double blob_log(double r2, double s, double sigma, double amp)
{
    const double t = s * s + sigma * sigma;
    return -sigma * sigma * amp * s * s / t * (r2 / (t * t) - 2 / t) * std::exp(-r2 / (2 * t));
}

TEST(GaussianCpu, ConstantStaysConstant)
{
    for (auto [w, h] : {std::pair{1, 1}, {17, 5}, {40, 33}}) {
        const ImageF img(w, h, 3, 0.375f);
        EXPECT_TRUE(images_near(gaussian_blur_cpu(img, {2.5f}), img, 1e-6f, 0.0f)) << w << "x" << h;
    }
}

TEST(GaussianCpu, BlobMatchesContinuousConvolution)
{
    const float s = 4.0f, sigma = 2.0f, amp = 0.8f, base = 0.1f;
    const ImageF img = blob(81, 67, 40, 33, s, base, amp);
    const ImageF out = gaussian_blur_cpu(img, {sigma});
    double worst = 0.0;
    for (int y = 13; y < 54; ++y)
        for (int x = 20; x < 61; ++x) {
            const double r2 = (x - 40.0) * (x - 40.0) + (y - 33.0) * (y - 33.0);
            worst = std::max(worst, std::abs(out.at(x, y) - blob_blur(r2, s, sigma, base, amp)));
        }
    EXPECT_LT(worst, 2e-3 * amp);  // sampling + truncation at 3 sigma
}

TEST(GaussianCpu, SeparableEqualsBruteForce2D)
{
    const ImageF img = test_image(23, 19, 2, 7);
    const float sigma = 1.3f;
    const std::vector<float> g = gaussian_weights(sigma);
    const int r = filter_radius(sigma);
    ImageF expect(23, 19, 2);
    for (int c = 0; c < 2; ++c)
        for (int y = 0; y < 19; ++y)
            for (int x = 0; x < 23; ++x) {
                double acc = 0.0;
                for (int j = -r; j <= r; ++j)
                    for (int i = -r; i <= r; ++i) acc += double(g[j + r]) * g[i + r] * img.clamped(x + i, y + j, c);
                expect.at(x, y, c) = static_cast<float>(acc);
            }
    EXPECT_TRUE(images_near(gaussian_blur_cpu(img, {sigma}), expect, 2e-6f, 1e-6f));
}

TEST(LogCpu, ConstantGivesZero)
{
    for (auto [w, h] : {std::pair{1, 1}, {17, 5}, {64, 48}})
        for (float sigma : {0.5f, 1.0f, 4.0f}) {
            const ImageF out = log_filter_cpu(ImageF(w, h, 1, 0.7f), {sigma, 1});
            EXPECT_TRUE(images_near(out, ImageF(w, h, 1, 0.0f), 1e-6f, 0.0f)) << w << "x" << h << " sigma " << sigma;
        }
}

TEST(LogCpu, QuadraticGivesExactScaledLaplacian)
{
    // I = 0.001 (x^2 + y^2): lap = 0.004, response = -sigma^2 * 0.004 away from borders.
    const float sigma = 1.5f;
    ImageF img(41, 41, 1);
    for (int y = 0; y < 41; ++y)
        for (int x = 0; x < 41; ++x) img.at(x, y) = 0.001f * float((x - 20) * (x - 20) + (y - 20) * (y - 20));
    const ImageF out = log_filter_cpu(img, {sigma, 1});
    for (int y = 8; y < 33; y += 4)
        for (int x = 8; x < 33; x += 4) EXPECT_NEAR(out.at(x, y), -sigma * sigma * 0.004f, 2e-6f);
}

TEST(LogCpu, BlobMatchesAnalyticResponse)
{
    const float s = 3.0f, sigma = 2.0f, amp = -0.7f;  // a dark blob on white paper
    const ImageF img = blob(71, 61, 35, 30, s, 0.9f, amp);
    const ImageF out = log_filter_cpu(img, {sigma, 1});
    double worst = 0.0, peak = 0.0;
    for (int y = 10; y < 51; ++y)
        for (int x = 15; x < 56; ++x) {
            const double r2 = (x - 35.0) * (x - 35.0) + (y - 30.0) * (y - 30.0);
            const double expect = blob_log(r2, s, sigma, amp);
            worst = std::max(worst, std::abs(out.at(x, y) - expect));
            peak = std::max(peak, std::abs(expect));
        }
    EXPECT_LT(worst, 0.02 * peak);
    EXPECT_LT(out.at(35, 30), 0.0f);  // dark centre responds negatively (Sykora's convention)
}

TEST(LogCpu, DarkLineMatchesAnalyticProfile)
{
    // I = 1 - A exp(-(x - c)^2 / 2 s^2), vertical line: response = sigma^2 A s/sqrt(t) (x^2/t^2 - 1/t) e^{-x^2/2t}.
    const float s = 1.5f, sigma = 1.5f, amp = 0.9f;
    ImageF img(61, 9, 1);
    for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 61; ++x) img.at(x, y) = 1.0f - amp * std::exp(-float((x - 30) * (x - 30)) / (2 * s * s));
    const ImageF out = log_filter_cpu(img, {sigma, 1});
    const double t = s * s + sigma * sigma;
    const double peak = sigma * sigma * amp * s / std::sqrt(t) / t;
    for (int x = 20; x <= 40; ++x) {
        const double d2 = (x - 30.0) * (x - 30.0);
        const double expect = sigma * sigma * amp * s / std::sqrt(t) * (d2 / (t * t) - 1 / t) * std::exp(-d2 / (2 * t));
        EXPECT_NEAR(out.at(x, 4), expect, 0.03 * peak) << x;
    }
    EXPECT_LT(out.at(30, 4), -0.9 * peak);
}

TEST(LogCpu, NegativeMaskCoversTheDarkLine)
{
    ImageF img(40, 10, 1, 1.0f);
    for (int y = 0; y < 10; ++y) img.at(20, y) = 0.0f;
    const ImageU8 mask = log_negative_mask_cpu(log_filter_cpu(img, {1.0f, 1}), {});
    for (int y = 0; y < 10; ++y) {
        EXPECT_EQ(mask.at(20, y), 1);
        EXPECT_EQ(mask.at(5, y), 0);  // flat paper
        EXPECT_EQ(mask.at(35, y), 0);
    }
}

TEST(Upsample4xCpu, LinearRampIsReproducedInTheInterior)
{
    ImageF img(9, 7, 1);
    for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x) img.at(x, y) = 0.1f * x + 0.05f * y;
    const ImageF up = upsample4x_cpu(img);
    ASSERT_EQ(up.width(), 36);
    ASSERT_EQ(up.height(), 28);
    for (int y = 2; y < 26; ++y)
        for (int x = 2; x < 34; ++x) {
            const float u = (x + 0.5f) / 4 - 0.5f, v = (y + 0.5f) / 4 - 0.5f;
            EXPECT_NEAR(up.at(x, y), 0.1f * u + 0.05f * v, 1e-6f);
        }
    EXPECT_FLOAT_EQ(up.at(0, 0), img.at(0, 0));  // clamp-to-edge corner
}

TEST(Log4xCpu, BlobMatchesAnalyticResponseOnTheDenseGrid)
{
    const float s = 3.0f, sigma = 1.5f, amp = -0.8f;
    const ImageF img = blob(41, 37, 20, 18, s, 0.9f, amp);
    const ImageF out = log_filter_cpu(img, {sigma, 4});
    ASSERT_EQ(out.width(), 164);
    ASSERT_EQ(out.height(), 148);
    double worst = 0.0, peak = 0.0;
    for (int y = 40; y < 108; ++y)
        for (int x = 40; x < 124; ++x) {
            const double u = (x + 0.5) / 4 - 0.5 - 20, v = (y + 0.5) / 4 - 0.5 - 18;
            const double expect = blob_log(u * u + v * v, s, sigma, amp);
            worst = std::max(worst, std::abs(out.at(x, y) - expect));
            peak = std::max(peak, std::abs(expect));
        }
    EXPECT_LT(worst, 0.03 * peak);  // bilinear interpolation error of the input dominates
}

TEST(FilterCpu, RejectsBadParameters)
{
    const ImageF img(8, 8, 1, 0.5f);
    EXPECT_THROW(gaussian_blur(img, {0.0f}, Exec::cpu()), InvalidArgument);
    EXPECT_THROW(log_filter_cpu(img, {-1.0f, 1}), InvalidArgument);
    EXPECT_THROW(log_filter_cpu(img, {1.0f, 2}), InvalidArgument);
    EXPECT_THROW(log_filter_cpu(img, {1000.0f, 1}), InvalidArgument);
}

// The fast path (fused rows ring, folded taps, polyphase 4x) against the plain reference, on every sweep
// table this CPU runs. Tolerance per sample: |fast - ref| <= 2e-6 * scale + 2e-5 * |ref| with scale =
// max(1, max |ref|): the same sums in another order, with FMA on AVX2 (float rounding, ~1e-7 seen).
struct FastCase {
    int w, h;
};
class FastEqualsReference : public ::testing::TestWithParam<FastCase> {
protected:
    void TearDown() override { detail::force_sweeps(nullptr); }
    static std::vector<const detail::Sweeps*> tables()
    {
        std::vector<const detail::Sweeps*> t{&detail::sweeps_baseline()};
        if (detail::sweeps_avx2() && &detail::sweeps() == detail::sweeps_avx2()) t.push_back(detail::sweeps_avx2());
        return t;
    }
    static ::testing::AssertionResult close(const ImageF& fast, const ImageF& ref)
    {
        float scale = 1.0f;
        for (float v : ref.data()) scale = std::max(scale, std::abs(v));
        return images_near(fast, ref, 2e-6f * scale, 2e-5f);
    }
};

TEST_P(FastEqualsReference, Gaussian)
{
    const auto [w, h] = GetParam();
    const ImageF img = test_image(w, h, 3, 21);
    for (const detail::Sweeps* table : tables()) {
        detail::force_sweeps(table);
        for (float sigma : {0.3f, 0.8f, 2.0f, 2.5f, 9.4f})
            EXPECT_TRUE(close(gaussian_blur_cpu(img, {sigma}), gaussian_blur_reference(img, {sigma})))
                << w << "x" << h << " sigma " << sigma << " " << table->isa;
    }
}

TEST_P(FastEqualsReference, Log)
{
    const auto [w, h] = GetParam();
    const ImageF img = test_image(w, h, 2, 22);
    for (const detail::Sweeps* table : tables()) {
        detail::force_sweeps(table);
        for (float sigma : {0.7f, 1.5f, 2.0f, 4.0f})
            EXPECT_TRUE(close(log_filter_cpu(img, {sigma, 1}), log_filter_reference(img, {sigma, 1})))
                << w << "x" << h << " sigma " << sigma << " " << table->isa;
    }
}

TEST_P(FastEqualsReference, Log4x)
{
    const auto [w, h] = GetParam();
    const ImageF img = test_image(w, h, 1, 23);
    for (const detail::Sweeps* table : tables()) {
        detail::force_sweeps(table);
        for (float sigma : {0.5f, 1.0f}) {
            if (w * h > 100000 && sigma != 1.0f) continue;  // the reference takes ~0.5 s at 720x576
            EXPECT_TRUE(close(log_filter_cpu(img, {sigma, 4}), log_filter_reference(img, {sigma, 4})))
                << w << "x" << h << " sigma " << sigma << " " << table->isa;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(OddSizes, FastEqualsReference,
                         ::testing::Values(FastCase{1, 1}, FastCase{17, 5}, FastCase{5, 17}, FastCase{333, 257},
                                           FastCase{720, 576}),
                         [](const auto& p) { return std::to_string(p.param.w) + "x" + std::to_string(p.param.h); });

TEST(Polyphase4, EqualsUpsamplingThenFiltering1D)
{
    // One row: the dense kernel applied to the bilinearly upsampled row (clamped on the dense grid),
    // in double, against the polyphase taps applied to the input (clamped on the input grid).
    const std::vector<float> c = log_weights(4.0f).second;
    const int r = static_cast<int>(c.size() / 2), n = 7;
    const std::vector<double> in{0.3, -1.0, 2.0, 0.5, 0.25, 4.0, -0.75};
    const auto at = [&](int i) { return in[static_cast<std::size_t>(std::clamp(i, 0, n - 1))]; };
    const auto dense = [&](int x) {
        x = std::clamp(x, 0, 4 * n - 1);
        const double u = (x + 0.5) / 4 - 0.5;
        const int x0 = static_cast<int>(std::floor(u));
        return at(x0) * (1 - (u - x0)) + at(x0 + 1) * (u - x0);
    };
    const Polyphase4 p = polyphase4(c);
    EXPECT_LE(p.lo, 0);
    EXPECT_EQ(p.hi, -p.lo);  // phases mirror
    for (int x = 0; x < 4 * n; ++x) {
        double expect = 0.0, got = 0.0;
        for (int o = -r; o <= r; ++o) expect += c[o + r] * dense(x + o);
        for (int m = p.lo; m <= p.hi; ++m) got += p.taps[(x % 4) * p.count() + m - p.lo] * at(x / 4 + m);
        EXPECT_NEAR(got, expect, 1e-6) << x;
    }
}

}  // namespace
}  // namespace celkit::ops
