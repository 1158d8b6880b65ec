// Texture sampling (ops/texture_sample.hpp), CPU vs GPU on odd output and texture sizes for
// magnifying, minifying and rotated maps, validation layer on (the CPU reference's own tests:
// test_texture_sample.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "celkit/ops/texture_sample.hpp"
#include "gpu_test.hpp"
#include "texture_sample_test_util.hpp"

namespace celkit::test {
namespace {

using ops::Affine2;
using ops::Exec;
using ops::MipChain;

struct Case {
    int w, h;    // output
    int tw, th;  // texture
};

// A gently warped coordinate map (the lod varies over the image) and three labels in bands and a disk.
void make_scene(int w, int h, ImageF& coords, ImageI32& labels)
{
    coords = ImageF(w, h, 2);
    labels = ImageI32(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float px = x + 0.5f, py = y + 0.5f;
            const float k = 1.0f + 0.35f * std::sin(0.021f * px + 0.013f * py);  // local scale 0.65 .. 1.35
            coords.at(x, y, 0) = k * px + 3.0f * std::sin(0.05f * py);
            coords.at(x, y, 1) = k * py + 2.0f * std::cos(0.04f * px);
            const float dx = px - 0.6f * w, dy = py - 0.4f * h;
            labels.at(x, y) = dx * dx + dy * dy < 0.1f * w * h ? 2 : (x / 7 + y / 5) % 2;
        }
}

class TextureSampleDevice : public GpuTest {
protected:
    // 8-bit texels filtered with the device's sub-texel precision (on llvmpipe: 8-bit fixed-point
    // weights, mipmap fraction and intermediate results): 2/255 plus one sub-texel step.
    static float tolerance()
    {
        VkPhysicalDeviceProperties props{};
        vkGetPhysicalDeviceProperties(context().physical_device(), &props);
        return 2.0f / 255.0f + 1.0f / float(1u << props.limits.subTexelPrecisionBits);
    }
};

class TextureSampleConformance : public TextureSampleDevice, public ::testing::WithParamInterface<Case> {};

TEST_P(TextureSampleConformance, MatchesCpu)
{
    const Case p = GetParam();
    ImageF coords;
    ImageI32 labels;
    make_scene(p.w, p.h, coords, labels);
    const MipChain chain = ops::build_mip_chain(smooth_texture(p.tw, p.th, 13));
    const ImageF in(p.w, p.h, 4, -7.0f);  // sentinel: must survive at the other labels' pixels
    const struct {
        const char* name;
        Affine2 map;
    } maps[] = {{"magnified", Affine2::placement(3.0f, 0.0f, {1.5f, -2.0f})},
                {"minified", Affine2::scaling(3.7f)},  // lod about 1.9 (1.3 .. 2.3 with the warp)
                {"rotated", Affine2::placement(0.6f, 33.0f, {-5.0f, 7.0f})},
                {"far", Affine2::placement(1.0f / 23.0f, -71.0f, {0.0f, 0.0f})}};  // the coarsest levels
    const float tol = tolerance();
    for (const auto& m : maps)
        for (int label : {0, 1, 2}) {
            const ImageF cpu = ops::sample_texture(chain, coords, labels, label, m.map, in, Exec::cpu());
            const ImageF gpu = ops::sample_texture(chain, coords, labels, label, m.map, in, Exec::gpu(context()));
            float worst = 0.0f;
            for (int c = 0; c < 4; ++c)
                for (int y = 0; y < p.h; ++y)
                    for (int x = 0; x < p.w; ++x) {
                        if (labels.at(x, y) != label) {
                            ASSERT_EQ(gpu.at(x, y, c), -7.0f) << "other label's pixel written at " << x << "," << y;
                            continue;
                        }
                        worst = std::max(worst, std::abs(gpu.at(x, y, c) - cpu.at(x, y, c)));
                    }
            EXPECT_LE(worst, tol) << m.name << " label " << label;
            std::printf("[texture_sample] %dx%d tex %dx%d %-9s label %d: max |gpu - cpu| = %.2f/255\n", p.w, p.h, p.tw,
                        p.th, m.name, label, worst * 255.0f);
        }
}

INSTANTIATE_TEST_SUITE_P(TextureSampleOddSizes, TextureSampleConformance,
                         ::testing::Values(Case{1, 1, 64, 64}, Case{17, 5, 37, 23}, Case{17, 5, 3, 2},
                                           Case{17, 5, 1, 1}, Case{333, 257, 64, 64}, Case{333, 257, 37, 23},
                                           Case{720, 576, 64, 64}),
                         [](const auto& i) {
                             const Case& c = i.param;
                             return std::to_string(c.w) + "x" + std::to_string(c.h) + "_tex" + std::to_string(c.tw) +
                                    "x" + std::to_string(c.th);
                         });

class TextureSampleGpu : public TextureSampleDevice {};

// Random texels (the worst case for filter precision: neighbours differ by up to 1) over a whole
// 720x576 frame at lod 0 .. 0.4 and between levels 1 and 2, through the resident-texture API (one
// upload, several dispatches in one recording), and the dispatch time: the best of 5, after a warm-up
// dispatch (lavapipe compiles a shader variant for the sampler state at the first one).
TEST_F(TextureSampleGpu, RandomTexelsAndTiming)
{
    const int w = 720, h = 576;
    ImageF coords;
    ImageI32 labels;
    make_scene(w, h, coords, labels);
    const ImageI32 all(w, h, 1, 0);
    const MipChain chain = ops::build_mip_chain(random_texture(256, 256, 14));
    for (const Affine2& map : {Affine2::identity(), Affine2::placement(0.4f, 20.0f, {0.0f, 0.0f})}) {
        ImageF cpu;
        ops::sample_texture_cpu(chain, coords, all, 0, map, cpu);
        gpu::Recorder rec(context());
        ops::GpuTexture texture(rec, chain);
        gpu::GpuImage gpu_coords(context(), w, h, 2), rgba(context(), w, h, 4);
        const gpu::Buffer label_buffer(context(), all.plane_size() * 4,
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                       gpu::MemoryUsage::device_local);
        gpu::upload(rec, gpu_coords, coords);
        rec.upload(label_buffer, std::as_bytes(all.data()));
        for (int i = 0; i < 6; ++i) ops::sample_texture_gpu(rec, texture, gpu_coords, label_buffer, 0, map, rgba);
        ImageF gpu;
        gpu::download(rec, rgba, gpu);
        const std::vector<gpu::PassTime> times = rec.submit();
        float worst = 0.0f;
        for (std::size_t i = 0; i < cpu.data().size(); ++i)
            worst = std::max(worst, std::abs(gpu.data()[i] - cpu.data()[i]));
        EXPECT_LE(worst, tolerance());
        double best = -1.0;
        int seen = 0;
        for (const auto& t : times)
            if (t.name == "texture_sample" && seen++ > 0 && t.gpu_ms >= 0.0)
                best = best < 0.0 ? t.gpu_ms : std::min(best, t.gpu_ms);
        std::printf(
            "[texture_sample] random 256x256 texels: max |gpu - cpu| = %.2f/255; 720x576 dispatch %.2f ms (%s)\n",
            worst * 255.0f, best, context().caps().name.c_str());
    }
}

// An explicit region on the GPU: the label's pixels outside it stay untouched, those inside match the
// CPU reference with the same region; an empty region records nothing.
TEST_F(TextureSampleGpu, RegionLimitsWrites)
{
    const int w = 61, h = 29;
    ImageF coords;
    ImageI32 labels;
    make_scene(w, h, coords, labels);
    const MipChain chain = ops::build_mip_chain(smooth_texture(37, 23, 16));
    const Affine2 map = Affine2::placement(0.5f, 10.0f, {2.0f, 1.0f});
    const ops::PixelRect region{13, 3, 30, 17};
    ImageF cpu(w, h, 4, -7.0f);
    ops::sample_texture_cpu(chain, coords, labels, 1, map, cpu, region);
    gpu::Recorder rec(context());
    ops::GpuTexture texture(rec, chain);
    EXPECT_EQ(texture.level_count(), chain.level_count());
    gpu::GpuImage gpu_coords(context(), w, h, 2), rgba(context(), w, h, 4);
    const gpu::Buffer label_buffer(context(), labels.plane_size() * 4,
                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                   gpu::MemoryUsage::device_local);
    gpu::upload(rec, gpu_coords, coords);
    gpu::upload(rec, rgba, ImageF(w, h, 4, -7.0f));
    rec.upload(label_buffer, std::as_bytes(labels.data()));
    ops::sample_texture_gpu(rec, texture, gpu_coords, label_buffer, 1, map, rgba, region);
    ops::sample_texture_gpu(rec, texture, gpu_coords, label_buffer, 1, Affine2::scaling(9.0f), rgba, ops::PixelRect{});
    ImageF gpu;
    gpu::download(rec, rgba, gpu);
    rec.submit();
    int written = 0;
    for (int c = 0; c < 4; ++c)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (cpu.at(x, y, c) == -7.0f) {
                    ASSERT_EQ(gpu.at(x, y, c), -7.0f) << x << "," << y;
                } else {
                    ++written;
                    ASSERT_NEAR(gpu.at(x, y, c), cpu.at(x, y, c), tolerance()) << x << "," << y;
                }
            }
    EXPECT_GT(written, 100);
}

}  // namespace
}  // namespace celkit::test
