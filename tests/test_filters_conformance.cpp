// CPU-vs-GPU conformance of every filter operator on lavapipe (or the chosen device) at sizes that are
// not multiples of any workgroup size, validation layer on, against the plain CPU reference
// (gaussian_blur_reference, log_filter_reference; the fast CPU path is tested against it in
// test_filters_cpu.cpp). Tolerance per sample:
// |gpu - cpu| <= 1e-5 * scale + 1e-4 * |cpu|, with scale = max(1, max |cpu|) (fp32, different
// summation order and FMA contraction on the GPU).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/ops/log_filter.hpp"
#include "gpu_test.hpp"
#include "test_util.hpp"

namespace celkit::test {
namespace {

using ops::Exec;

struct Size {
    int w, h;
};

::testing::AssertionResult conforms(const ImageF& gpu, const ImageF& cpu)
{
    float scale = 1.0f;
    for (float v : cpu.data()) scale = std::max(scale, std::abs(v));
    return images_near(gpu, cpu, 1e-5f * scale, 1e-4f);
}

class Conformance : public GpuTest, public ::testing::WithParamInterface<Size> {};

TEST_P(Conformance, GaussianBlur)
{
    const auto [w, h] = GetParam();
    for (int channels : {1, 3, 4}) {
        const ImageF img = test_image(w, h, channels, 11);
        for (float sigma : {0.8f, 2.5f}) {
            const ImageF cpu = ops::gaussian_blur_reference(img, {sigma});
            const ImageF gpu = ops::gaussian_blur(img, {sigma}, Exec::gpu(context()));
            EXPECT_TRUE(conforms(gpu, cpu)) << w << "x" << h << "x" << channels << " sigma " << sigma;
        }
    }
}

TEST_P(Conformance, Log)
{
    const auto [w, h] = GetParam();
    const ImageF img = test_image(w, h, 1, 12);
    for (float sigma : {0.7f, 1.5f, 4.0f}) {
        const ImageF cpu = ops::log_filter_reference(img, {sigma, 1});
        const ImageF gpu = ops::log_filter(img, {sigma, 1}, Exec::gpu(context()));
        EXPECT_TRUE(conforms(gpu, cpu)) << w << "x" << h << " sigma " << sigma;
    }
}

TEST_P(Conformance, Log4x)
{
    const auto [w, h] = GetParam();
    const ImageF img = test_image(w, h, 1, 13);
    const ImageF cpu = ops::log_filter_reference(img, {1.0f, 4});
    const ImageF gpu = ops::log_filter(img, {1.0f, 4}, Exec::gpu(context()));
    EXPECT_EQ(gpu.width(), 4 * w);
    EXPECT_TRUE(conforms(gpu, cpu)) << w << "x" << h;
}

// Forced small bands exercise the banded path (used for dense grids over maxStorageBufferRange):
// halos, the shorter last band and clamping at the true image edges.
// Radii past the push-constant limit (kernels.hpp) read the weights buffer instead: both paths tested.
TEST_F(GpuTest, LargeRadiiUseTheWeightsBuffer)
{
    const ImageF img = test_image(333, 257, 2, 16);
    for (float sigma : {9.0f, 9.4f, 30.0f}) {  // gaussian radius 27 (inline), 29, 90
        const ImageF cpu = ops::gaussian_blur_reference(img, {sigma});
        EXPECT_TRUE(conforms(ops::gaussian_blur(img, {sigma}, Exec::gpu(context())), cpu)) << sigma;
    }
    for (float sigma : {6.25f, 6.3f, 20.0f}) {  // LoG radius 25 (inline), 26, 80
        const ImageF cpu = ops::log_filter_reference(img, {sigma, 1});
        EXPECT_TRUE(conforms(ops::log_filter(img, {sigma, 1}, Exec::gpu(context())), cpu)) << sigma;
    }
}

TEST_F(GpuTest, Log4xBandedEqualsCpu)
{
    for (auto [w, h, band] : {std::tuple{17, 5, 3}, {333, 257, 50}}) {
        const ImageF img = test_image(w, h, 2, 15);
        ops::LogParams params{1.0f, 4};
        const ImageF cpu = ops::log_filter_reference(img, params);
        params.gpu_band_rows = band;
        const ImageF gpu = ops::log_filter(img, params, Exec::gpu(context()));
        EXPECT_TRUE(conforms(gpu, cpu)) << w << "x" << h << " band " << band;
    }
}

// The 4x LoG's column pass streams up to 16 taps per phase (sigma <= 1.6) and takes a blocked kernel
// beyond: sigma 0.5 (7 taps), 1.5 (15) and 2 (19), whole and in bands.
TEST_F(GpuTest, Log4xEveryColumnKernelEqualsCpu)
{
    const ImageF img = test_image(61, 37, 1, 17);
    for (float sigma : {0.5f, 1.5f, 2.0f})
        for (int band : {0, 7}) {
            ops::LogParams params{sigma, 4};
            const ImageF cpu = ops::log_filter_reference(img, params);
            params.gpu_band_rows = band;
            EXPECT_TRUE(conforms(ops::log_filter(img, params, Exec::gpu(context())), cpu))
                << "sigma " << sigma << " band " << band;
        }
}

TEST_P(Conformance, LogNegativeMask)
{
    const auto [w, h] = GetParam();
    const ImageF response = ops::log_filter(test_image(w, h, 1, 14), {1.0f, 1}, Exec::cpu());
    const ops::LogMaskParams params{1e-3f};
    const ImageU8 cpu = ops::log_negative_mask(response, params, Exec::cpu());
    const ImageU8 gpu = ops::log_negative_mask(response, params, Exec::gpu(context()));
    // Same input on both sides, so the masks must agree exactly.
    EXPECT_TRUE(std::equal(cpu.data().begin(), cpu.data().end(), gpu.data().begin())) << w << "x" << h;
}

INSTANTIATE_TEST_SUITE_P(OddSizes, Conformance,
                         ::testing::Values(Size{1, 1}, Size{17, 5}, Size{333, 257}, Size{720, 576}),
                         [](const auto& p) { return std::to_string(p.param.w) + "x" + std::to_string(p.param.h); });

}  // namespace
}  // namespace celkit::test
