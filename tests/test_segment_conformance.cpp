// CPU vs GPU for the GPU steps of segmentation (validation layer on): the dense outline inputs
// (upsampled intensity, sharpened intensity: |gpu - cpu| <= 1e-5 + 1e-4 |cpu|; LoG-negative mask equal
// except where the response is within 1e-4 of the threshold), in whole and in forced bands; the sigma
// fit; and the whole pipeline, whose label maps agree on >= 99.9% of the pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "celkit/segment/segment.hpp"
#include "gpu_test.hpp"
#include "segment_test_util.hpp"
#include "test_util.hpp"

namespace celkit::test {
namespace {

using ops::Exec;

void expect_inputs_conform(const segment::OutlineInputs& gpu, const segment::OutlineInputs& cpu, float threshold)
{
    EXPECT_TRUE(images_near(gpu.intensity, cpu.intensity, 1e-5f, 1e-4f));
    EXPECT_TRUE(images_near(gpu.sharpened, cpu.sharpened, 1e-5f, 1e-4f));
    ASSERT_EQ(gpu.negative.data().size(), cpu.negative.data().size());
    std::size_t differ = 0;
    for (std::size_t p = 0; p < cpu.negative.data().size(); ++p) {
        if (gpu.negative.data()[p] == cpu.negative.data()[p]) continue;
        const float response = cpu.sharpened.data()[p] - cpu.intensity.data()[p];
        EXPECT_LT(std::abs(response + threshold), 1e-4f) << "pixel " << p;
        ++differ;
    }
    EXPECT_LE(differ, cpu.negative.data().size() / 10000 + 1);
}

struct Size {
    int w, h;
};
class SegmentConformance : public GpuTest, public ::testing::WithParamInterface<Size> {};

TEST_P(SegmentConformance, OutlineInputs)
{
    const auto [w, h] = GetParam();
    const ImageF img = test_image(w, h, 1, 21);
    for (int s : {4, 1}) {
        const segment::OutlineInputParams params{1.2f, s, 0.02f};
        expect_inputs_conform(segment::outline_inputs(img, params, Exec::gpu(context())),
                              segment::outline_inputs_cpu(img, params), params.threshold);
    }
}

INSTANTIATE_TEST_SUITE_P(Sizes, SegmentConformance,
                         ::testing::Values(Size{1, 1}, Size{17, 5}, Size{333, 257}, Size{720, 576}),
                         [](const auto& p) { return std::to_string(p.param.w) + "x" + std::to_string(p.param.h); });

// Bands of a few input rows: halos, the short last band, the true image edges.
TEST_F(GpuTest, SegmentOutlineInputsInBands)
{
    const ImageF img = test_image(61, 47, 1, 22);
    for (int band : {1, 5, 16}) {
        segment::OutlineInputParams params{0.9f, 4, 0.02f};
        params.gpu_band_rows = band;
        expect_inputs_conform(segment::outline_inputs(img, params, Exec::gpu(context())),
                              segment::outline_inputs_cpu(img, params), params.threshold);
    }
}

TEST_F(GpuTest, SegmentSigmaFitAndPipelineMatchTheCpu)
{
    const sample::CartoonArt art = sample::make_cartoon({}, sample::default_cartoon_shapes());
    const segment::Segmentation cpu = segment::segment(art.image, {}, Exec::cpu());
    const segment::Segmentation gpu = segment::segment(art.image, {}, Exec::gpu(context()));
    EXPECT_EQ(gpu.sigma, cpu.sigma);
    ASSERT_EQ(gpu.labels.data().size(), cpu.labels.data().size());
    std::size_t differ = 0;
    for (std::size_t p = 0; p < cpu.labels.data().size(); ++p) differ += gpu.labels.data()[p] != cpu.labels.data()[p];
    EXPECT_LE(differ, cpu.labels.data().size() / 1000) << differ << " pixels differ";
    EXPECT_EQ(gpu.regions.size(), cpu.regions.size());
    std::printf("CPU vs GPU segmentation: %zu of %zu labels differ\n", differ, cpu.labels.data().size());
}

}  // namespace
}  // namespace celkit::test
