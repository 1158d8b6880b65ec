// Texture sampling (ops/texture_sample.hpp): the CPU reference against texel values, means and a
// brute-force periodic tent filter, the mip chain and the level of detail (CPU vs GPU:
// test_texture_sample_conformance.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "celkit/ops/texture_sample.hpp"
#include "texture_sample_test_util.hpp"

namespace celkit::test {
namespace {

using ops::Affine2;
using ops::Exec;
using ops::MipChain;

TEST(TextureSampleCpu, MipChainShapesAndQuantisation)
{
    const MipChain chain = ops::build_mip_chain(random_texture(37, 23, 1));
    ASSERT_EQ(chain.level_count(), 6);  // 37x23 18x11 9x5 4x2 2x1 1x1
    const int sizes[6][2] = {{37, 23}, {18, 11}, {9, 5}, {4, 2}, {2, 1}, {1, 1}};
    for (int k = 0; k < 6; ++k) {
        EXPECT_EQ(chain.levels[k].width(), sizes[k][0]) << k;
        EXPECT_EQ(chain.levels[k].height(), sizes[k][1]) << k;
        EXPECT_EQ(chain.levels[k].channels(), 4);
        for (float v : chain.levels[k].data()) EXPECT_EQ(v, std::round(v * 255.0f) / 255.0f);
    }
    EXPECT_EQ(ops::build_mip_chain(ImageF(64, 1, 1)).level_count(), 7);
    EXPECT_EQ(ops::build_mip_chain(ImageF(1, 1, 3)).level_count(), 1);
}

TEST(TextureSampleCpu, MipLevelsAreAreaAverages)
{
    const ImageF t = random_texture(4, 6, 2);  // even: 2x2 boxes
    const MipChain chain = ops::build_mip_chain(t);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 2; ++x)
            for (int c = 0; c < 4; ++c) {
                const float mean = (t.at(2 * x, 2 * y, c) + t.at(2 * x + 1, 2 * y, c) + t.at(2 * x, 2 * y + 1, c) +
                                    t.at(2 * x + 1, 2 * y + 1, c)) /
                                   4;
                EXPECT_NEAR(chain.levels[1].at(x, y, c), mean, 0.5f / 255 + 1e-6f);
            }
    const ImageF odd = random_texture(3, 3, 3);  // 3x3 -> 1x1: the mean of all nine
    const MipChain odd_chain = ops::build_mip_chain(odd);
    ASSERT_EQ(odd_chain.level_count(), 2);
    for (int c = 0; c < 4; ++c) {
        float mean = 0;
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 3; ++x) mean += odd.at(x, y, c) / 9;
        EXPECT_NEAR(odd_chain.levels[1].at(0, 0, c), mean, 0.5f / 255 + 1e-6f);
    }
}

TEST(TextureSampleCpu, CheckerboardAveragesToGrey)
{
    for (auto [w, h] : {std::pair{64, 64}, std::pair{37, 23}}) {
        ImageF board(w, h, 1);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) board.at(x, y) = float((x + y) % 2);
        const MipChain chain = ops::build_mip_chain(board);
        const ImageF& last = chain.levels.back();
        ASSERT_EQ(last.width(), 1);
        ASSERT_EQ(last.height(), 1);
        const float mean = w * h % 2 ? 0.5f - 0.5f / (w * h) : 0.5f;  // odd counts have one more black
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(last.at(0, 0, c), mean, 1.5f / 255) << w << "x" << h;
        EXPECT_EQ(last.at(0, 0, 3), 1.0f);  // grey input: opaque
    }
}

TEST(TextureSampleCpu, ChannelExpansion)
{
    ImageF grey_alpha(2, 2, 2);
    grey_alpha.at(1, 0, 0) = 0.4f;
    grey_alpha.at(1, 0, 1) = 0.6f;
    const ImageF l0 = ops::build_mip_chain(grey_alpha).levels[0];
    const float g = std::round(0.4f * 255) / 255, a = std::round(0.6f * 255) / 255;
    expect_rgba_near(texel(l0, 1, 0), {g, g, g, a}, 0.0f, "grey + alpha");
    ImageF rgb(1, 1, 3, 2.0f);  // clamped to 1, alpha 1
    expect_rgba_near(texel(ops::build_mip_chain(rgb).levels[0], 0, 0), {1, 1, 1, 1}, 0.0f, "rgb");
}

TEST(TextureSampleCpu, IdentityMapReproducesTexelsAtLod0)
{
    const MipChain chain = ops::build_mip_chain(random_texture(37, 23, 4));
    const ImageF coords = centre_coords(37, 23);
    const ImageI32 labels(37, 23, 1, 0);
    ImageF out;
    ops::sample_texture_cpu(chain, coords, labels, 0, Affine2::identity(), out);
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 37; ++x) {
            EXPECT_EQ(ops::texture_lod(chain, coords, labels, Affine2::identity(), x, y), 0.0f);
            for (int c = 0; c < 4; ++c)
                ASSERT_NEAR(out.at(x, y, c), chain.levels[0].at(x, y, c), 1e-5f) << x << "," << y;
        }
}

TEST(TextureSampleCpu, ConstantTextureAtEveryLod)
{
    ImageF t(37, 23, 4);
    const float colour[4] = {0.2f, 0.4f, 0.6f, 0.8f};
    for (int c = 0; c < 4; ++c) std::fill(t.plane(c).begin(), t.plane(c).end(), colour[c]);
    const MipChain chain = ops::build_mip_chain(t);
    std::array<float, 4> q{};
    for (int c = 0; c < 4; ++c) q[c] = std::round(colour[c] * 255) / 255;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> pos(-100.0f, 100.0f), lod(0.0f, 5.0f);
    for (int i = 0; i < 200; ++i)
        expect_rgba_near(ops::sample_trilinear(chain, pos(rng), pos(rng), lod(rng)), q, 1e-6f, "");
    for (float scale : {0.3f, 1.0f, 3.7f, 40.0f}) {
        ImageF out;
        ops::sample_texture_cpu(chain, centre_coords(9, 7), ImageI32(9, 7, 1), 0, Affine2::scaling(scale), out);
        for (int c = 0; c < 4; ++c)
            for (float v : out.plane(c)) ASSERT_NEAR(v, q[c], 1e-6f) << scale;
    }
}

TEST(TextureSampleCpu, BilinearHalfwayIsTheMean)
{
    const MipChain chain = ops::build_mip_chain(random_texture(8, 5, 6));
    const ImageF& l0 = chain.levels[0];
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) {
            const auto a = texel(l0, x, y), b = texel(l0, x + 1, y), c = texel(l0, x, y + 1),
                       d = texel(l0, x + 1, y + 1);
            std::array<float, 4> two{}, four{};
            for (int k = 0; k < 4; ++k) {
                two[k] = (a[k] + b[k]) / 2;
                four[k] = (a[k] + b[k] + c[k] + d[k]) / 4;
            }
            expect_rgba_near(ops::sample_trilinear(chain, x + 1.0f, y + 0.5f, 0.0f), two, 1e-6f, "halfway along x");
            expect_rgba_near(ops::sample_trilinear(chain, x + 1.0f, y + 1.0f, 0.0f), four, 1e-6f, "between four");
        }
}

TEST(TextureSampleCpu, RepeatWraps)
{
    const MipChain chain = ops::build_mip_chain(random_texture(8, 5, 7));
    const ImageF& l0 = chain.levels[0];
    for (float tx : {0.3f, 2.5f, 7.9f})
        for (int k : {-3, -1, 1, 4}) {
            const auto a = ops::sample_trilinear(chain, tx, 1.25f, 0.0f);
            const auto b = ops::sample_trilinear(chain, tx + 8.0f * k, 1.25f - 5.0f * k, 0.0f);
            expect_rgba_near(b, a, 2e-5f, "period " + std::to_string(k));
        }
    // The left edge of texel 0 is halfway between the last texel and the first.
    std::array<float, 4> mean{};
    for (int c = 0; c < 4; ++c) mean[c] = (l0.at(7, 2, c) + l0.at(0, 2, c)) / 2;
    expect_rgba_near(ops::sample_trilinear(chain, 0.0f, 2.5f, 0.0f), mean, 1e-6f, "edge");
}

TEST(TextureSampleCpu, MatchesBruteForceTentFilter)
{
    for (auto [w, h] : {std::pair{37, 23}, std::pair{16, 16}}) {
        const MipChain chain = ops::build_mip_chain(random_texture(w, h, 8));
        std::mt19937 rng(9);
        std::uniform_real_distribution<float> pos(-50.0f, 80.0f), lod(0.0f, float(chain.level_count() - 1));
        for (int i = 0; i < 300; ++i) {
            const float tx = pos(rng), ty = pos(rng), l = i % 3 == 0 ? std::round(lod(rng)) : lod(rng);
            const int lo = int(std::floor(l)), hi = std::min(lo + 1, chain.level_count() - 1);
            const float f = l - lo;
            auto at_level = [&](int k) {
                const ImageF& level = chain.levels[k];  // level-k texels: T * W_k / W
                return brute_bilinear(level, double(tx) * level.width() / w, double(ty) * level.height() / h);
            };
            const auto a = at_level(lo), b = at_level(hi);
            std::array<float, 4> expect{};
            for (int c = 0; c < 4; ++c) expect[c] = (1 - f) * a[c] + f * b[c];
            expect_rgba_near(ops::sample_trilinear(chain, tx, ty, l), expect, 2e-5f,
                             std::to_string(tx) + "," + std::to_string(ty) + " lod " + std::to_string(l));
        }
    }
}

TEST(TextureSampleCpu, LodFromCoordinateDerivatives)
{
    const MipChain chain = ops::build_mip_chain(random_texture(64, 64, 10));  // 7 levels
    const ImageI32 labels(20, 12, 1, 0);
    // Coordinates scaled by 4, or a map scaling by 4 (rotated too): lod 2.
    for (const auto& [coords, map] :
         {std::pair{centre_coords(20, 12, 4.0f), Affine2::identity()},
          std::pair{centre_coords(20, 12), Affine2::scaling(4.0f)},
          std::pair{centre_coords(20, 12), Affine2::placement(0.25f, 30.0f, {3.0f, -2.0f})}})
        for (int y = 0; y < 12; ++y)
            for (int x = 0; x < 20; ++x) ASSERT_NEAR(ops::texture_lod(chain, coords, labels, map, x, y), 2.0f, 1e-5f);
    const ImageF coords = centre_coords(20, 12);
    EXPECT_NEAR(ops::texture_lod(chain, coords, labels, Affine2::scaling(3.7f), 5, 5), std::log2(3.7f), 1e-5f);
    EXPECT_EQ(ops::texture_lod(chain, coords, labels, Affine2::scaling(0.5f), 5, 5), 0.0f);     // magnified
    EXPECT_EQ(ops::texture_lod(chain, coords, labels, Affine2::scaling(1000.0f), 5, 5), 6.0f);  // clamped to the last
    // Anisotropic: the larger derivative decides.
    Affine2 aniso = Affine2::identity();
    aniso.m[0] = 2.0f;
    aniso.m[4] = 8.0f;
    EXPECT_NEAR(ops::texture_lod(chain, coords, labels, aniso, 5, 5), 3.0f, 1e-5f);
}

TEST(TextureSampleCpu, LodDifferencesStayInsideTheLabel)
{
    const MipChain chain = ops::build_mip_chain(random_texture(64, 64, 11));
    ImageF coords = centre_coords(10, 8, 4.0f);
    ImageI32 labels(10, 8, 1, 0);
    for (int y = 0; y < 8; ++y)
        for (int x = 6; x < 10; ++x) {
            labels.at(x, y) = 1;  // another region with unrelated coordinates
            coords.at(x, y, 0) = 1e4f * x;
            coords.at(x, y, 1) = -3e3f * y;
        }
    for (int y = 0; y < 8; ++y) {
        EXPECT_NEAR(ops::texture_lod(chain, coords, labels, Affine2::identity(), 5, y), 2.0f, 1e-5f);  // backward
        EXPECT_NEAR(ops::texture_lod(chain, coords, labels, Affine2::identity(), 9, y), 6.0f, 1e-5f);
    }
    // A one-pixel region has no derivatives: lod 0. A one-pixel-wide column only the vertical ones.
    labels.at(2, 3) = 2;
    EXPECT_EQ(ops::texture_lod(chain, coords, labels, Affine2::identity(), 2, 3), 0.0f);
    for (int y = 0; y < 8; ++y) labels.at(4, y) = 3;
    Affine2 aniso = Affine2::identity();
    aniso.m[0] = 16.0f;  // only dT/dx is large, and the column has none
    EXPECT_NEAR(ops::texture_lod(chain, coords, labels, aniso, 4, 5), 2.0f, 1e-5f);
}

TEST(TextureSampleCpu, OtherLabelsUntouched)
{
    const MipChain chain = ops::build_mip_chain(random_texture(16, 16, 12));
    ImageI32 labels(9, 7, 1, 0);
    for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x) labels.at(x, y) = (x + 2 * y) % 3;
    const ImageF in(9, 7, 4, -7.0f);
    const ImageF out =
        ops::sample_texture(chain, centre_coords(9, 7), labels, 1, Affine2::scaling(2.0f), in, Exec::cpu());
    for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x)
            for (int c = 0; c < 4; ++c) {
                if (labels.at(x, y) == 1)
                    EXPECT_GE(out.at(x, y, c), 0.0f);
                else
                    EXPECT_EQ(out.at(x, y, c), -7.0f);
            }
}

TEST(TextureSampleCpu, LabelBoundsAndRegions)
{
    ImageI32 labels(9, 7, 1, 0);
    labels.at(2, 1) = labels.at(6, 4) = labels.at(3, 5) = 4;
    const ops::PixelRect b = ops::label_bounds(labels, 4);
    EXPECT_EQ(b.x, 2);
    EXPECT_EQ(b.y, 1);
    EXPECT_EQ(b.width, 5);
    EXPECT_EQ(b.height, 5);
    EXPECT_TRUE(ops::label_bounds(labels, 5).empty());
    const ops::PixelRect clipped = ops::PixelRect{-3, 5, 20, 10}.clipped(9, 7);
    EXPECT_EQ(clipped.x, 0);
    EXPECT_EQ(clipped.y, 5);
    EXPECT_EQ(clipped.width, 9);
    EXPECT_EQ(clipped.height, 2);
    EXPECT_TRUE((ops::PixelRect{10, 0, 3, 3}.clipped(9, 7).empty()));
    // A region only limits the pixels written; the lod still sees neighbours outside it.
    const MipChain chain = ops::build_mip_chain(random_texture(16, 16, 15));
    const ImageF coords = centre_coords(9, 7);
    const ImageI32 all(9, 7, 1, 0);
    ImageF whole, part(9, 7, 4, -7.0f);
    ops::sample_texture_cpu(chain, coords, all, 0, Affine2::scaling(3.0f), whole);
    ops::sample_texture_cpu(chain, coords, all, 0, Affine2::scaling(3.0f), part, ops::PixelRect{8, 2, 5, 3});
    for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x)
            for (int c = 0; c < 4; ++c)
                EXPECT_EQ(part.at(x, y, c), x == 8 && y >= 2 && y < 5 ? whole.at(x, y, c) : -7.0f) << x << "," << y;
}

}  // namespace
}  // namespace celkit::test
