// Display packing (ops/pack_rgba8.hpp): the GPU pass against the CPU reference, byte for byte, on a
// 45 x 29 image (not a multiple of the 8 x 8 workgroup) with values below 0, above 1, at the rounding
// boundaries and NaN, for 1-4 channels and a scale/offset (the normals view); the CPU reference against
// the PNG writer's quantisation (what `celkit render` writes).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "celkit/core/color_space.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/pack_rgba8.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

class PackRgba8 : public GpuTest {};

ImageF test_image(int channels, unsigned seed)
{
    ImageF im(45, 29, channels);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-0.2f, 1.2f);
    for (float& v : im.data()) v = u(rng);
    im.data()[0] = NAN;
    im.data()[1] = 0.5f / 255.0f;   // rounds up to 1
    im.data()[2] = 254.5f / 255.0f;  // rounds up to 255
    im.data()[3] = 1.0f;
    return im;
}

std::vector<std::uint8_t> pack_gpu(gpu::Context& ctx, const ImageF& im, const ops::PackParams& p)
{
    gpu::GpuImage src(ctx, im.width(), im.height(), im.channels());
    gpu::Image2D dst(ctx, static_cast<std::uint32_t>(im.width()), static_cast<std::uint32_t>(im.height()), VK_FORMAT_R8G8B8A8_UNORM);
    gpu::Buffer out(ctx, im.plane_size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                                                   VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    gpu::MemoryUsage::device_local);
    std::vector<std::uint8_t> bytes(im.plane_size() * 4);
    gpu::Recorder rec(ctx);
    gpu::upload(rec, src, im);
    ops::pack_rgba8_gpu(rec, src, dst, p);
    rec.copy_image_to_buffer(dst, out);
    rec.download(out, std::as_writable_bytes(std::span<std::uint8_t>(bytes)));
    rec.submit();
    return bytes;
}

TEST_F(PackRgba8, GpuMatchesTheCpuReference)
{
    for (int channels = 1; channels <= 4; ++channels) {
        SCOPED_TRACE(std::to_string(channels) + " channels");
        const ImageF im = test_image(channels, 10u + static_cast<unsigned>(channels));
        for (const ops::PackParams p : {ops::PackParams{}, ops::PackParams{0.5f, 0.5f}}) {
            const std::vector<std::uint8_t> cpu = ops::pack_rgba8_cpu(im, p);
            EXPECT_EQ(pack_gpu(context(), im, p), cpu);
        }
        // A linear colour pass encoded to sRGB: the shader's pow may differ from std::pow by an ulp, so a
        // byte may be 1 off where the encoded value lies at a rounding tie.
        const ops::PackParams srgb{1.0f, 0.0f, true};
        const std::vector<std::uint8_t> cpu = ops::pack_rgba8_cpu(im, srgb), gpu = pack_gpu(context(), im, srgb);
        ASSERT_EQ(gpu.size(), cpu.size());
        std::size_t off = 0;
        for (std::size_t i = 0; i < cpu.size(); ++i) {
            EXPECT_LE(std::abs(int(gpu[i]) - int(cpu[i])), 1) << "byte " << i;
            off += gpu[i] != cpu[i];
        }
        EXPECT_LE(off, cpu.size() / 100);
        EXPECT_EQ(cpu[4 * 3 + 0], 255);  // 1.0 encodes to 1.0
    }
}

TEST(PackRgba8Cpu, SrgbEncodingIsThePngOfTheEncodedPass)
{
    // Linear values whose encodings are exact bytes: 0, 0.5 (188 of 255: 0.7354), 0.2140 (128), 1.
    ImageF im(4, 1, 3);
    const float linear[4] = {0.0f, 0.5f, srgb_to_linear(128.0f / 255.0f), 1.0f};
    for (int x = 0; x < 4; ++x)
        for (int c = 0; c < 3; ++c) im.at(x, 0, c) = linear[x];
    const std::vector<std::uint8_t> b = ops::pack_rgba8_cpu(im, {1.0f, 0.0f, true});
    EXPECT_EQ(b[0], 0);
    EXPECT_EQ(b[4], 188);
    EXPECT_EQ(b[8], 128);
    EXPECT_EQ(b[12], 255);
}

TEST_F(PackRgba8, LabelColoursMatchTheCpuReference)
{
    ImageI32 labels(37, 21, 1);
    for (std::size_t i = 0; i < labels.data().size(); ++i) labels.data()[i] = static_cast<int>((i * 7919u) % 700u);
    gpu::Context& ctx = context();
    gpu::Buffer src(ctx, labels.plane_size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    gpu::MemoryUsage::device_local);
    gpu::Image2D dst(ctx, 37, 21, VK_FORMAT_R8G8B8A8_UNORM);
    gpu::Buffer out(ctx, labels.plane_size() * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    gpu::MemoryUsage::device_local);
    std::vector<std::uint8_t> bytes(labels.plane_size() * 4);
    gpu::Recorder rec(ctx);
    rec.upload(src, std::as_bytes(labels.data()));
    ops::pack_labels_rgba8_gpu(rec, src, 37, 21, dst);
    rec.copy_image_to_buffer(dst, out);
    rec.download(out, std::as_writable_bytes(std::span<std::uint8_t>(bytes)));
    rec.submit();
    EXPECT_EQ(bytes, ops::pack_labels_rgba8_cpu(labels));
    EXPECT_EQ(ops::label_color(0), (std::array<std::uint8_t, 3>{0, 0, 0}));
    EXPECT_NE(ops::label_color(1), ops::label_color(2));
}

TEST_F(PackRgba8, CpuReferenceQuantisesLikeThePngWriter)
{
    const ImageF im = test_image(3, 4);
    const std::vector<std::uint8_t> packed = ops::pack_rgba8_cpu(im);
    EXPECT_EQ(packed[0], 0);      // NaN
    EXPECT_EQ(packed[4 * 1 + 0], 1);    // pixel 1 of channel 0: 0.5/255 rounds up
    EXPECT_EQ(packed[4 * 2 + 0], 255);  // 254.5/255 rounds up
    const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "celkit_pack_rgba8.png";
    io::write_png(file, im);
    const ImageF back = io::read_image(file).pixels;
    std::filesystem::remove(file);
    for (std::size_t i = 0; i < im.plane_size(); ++i)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(packed[i * 4 + static_cast<std::size_t>(c)], static_cast<int>(std::lround(back.plane(c)[i] * 255.0f))) << i;
    for (std::size_t i = 0; i < im.plane_size(); ++i) ASSERT_EQ(packed[i * 4 + 3], 255);
}

}  // namespace
}  // namespace celkit::test
