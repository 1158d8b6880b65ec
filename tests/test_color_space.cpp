// Colour encoding (core/color_space.hpp) against IEC 61966-2-1's published values and its own inverse;
// io::linear_pixels decodes what a PNG holds and leaves what an EXR holds.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "celkit/core/color_space.hpp"
#include "celkit/core/image_io.hpp"

namespace celkit::test {
namespace {

TEST(ColorSpace, KnownValuesOfTheSrgbCurve)
{
    EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-6f);     // mid grey
    EXPECT_NEAR(srgb_to_linear(0.04045f), 0.0031308f, 1e-7f);  // the toe's end, continuous
    EXPECT_NEAR(linear_to_srgb(0.18f), 0.461356f, 1e-6f);    // 18% grey card
    EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-6f);
    EXPECT_TRUE(std::isnan(linear_to_srgb(NAN)));
}

TEST(ColorSpace, EveryByteSurvivesDecodeAndEncode)
{
    for (int k = 0; k <= 255; ++k) {
        const float v = static_cast<float>(k) / 255.0f;
        EXPECT_EQ(std::lround(linear_to_srgb(srgb_to_linear(v)) * 255.0f), k) << k;
    }
    for (int k = 0; k <= 65535; k += 7) {
        const float v = static_cast<float>(k) / 65535.0f;
        EXPECT_EQ(std::lround(linear_to_srgb(srgb_to_linear(v)) * 65535.0f), k) << k;
    }
}

TEST(ColorSpace, AlphaIsNotEncoded)
{
    for (int channels = 1; channels <= 4; ++channels) {
        ImageF im(3, 2, channels, 0.5f);
        const ImageF lin = srgb_to_linear(im);
        const bool alpha = channels == 2 || channels == 4;
        for (int c = 0; c < channels; ++c) {
            const float want = alpha && c == channels - 1 ? 0.5f : srgb_to_linear(0.5f);
            EXPECT_FLOAT_EQ(lin.at(2, 1, c), want) << channels << " channels, channel " << c;
        }
        EXPECT_FLOAT_EQ(linear_to_srgb(lin).at(1, 1, 0), 0.5f);
    }
}

TEST(ColorSpace, PngIsDecodedAndExrIsLinear)
{
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("celkit_cs_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    ImageF im(5, 3, 4, 0.0f);
    for (int x = 0; x < 5; ++x)
        for (int c = 0; c < 4; ++c) im.at(x, 1, c) = static_cast<float>(x * 60 + c) / 255.0f;
    io::write_png(dir / "a.png", im);
    io::write_exr(dir / "a.exr", im);
    const ImageF png = io::linear_pixels(io::read_image(dir / "a.png"));
    const ImageF exr = io::linear_pixels(io::read_image(dir / "a.exr"));
    for (int x = 0; x < 5; ++x)
        for (int c = 0; c < 4; ++c) {
            const float stored = im.at(x, 1, c);
            EXPECT_NEAR(png.at(x, 1, c), c == 3 ? stored : srgb_to_linear(stored), 1e-6f);
            EXPECT_EQ(exr.at(x, 1, c), stored);
        }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
