// Texture sampling (ops/texture_sample.hpp): the CPU reference against texel values, means and a
// brute-force periodic tent filter, the mip chain and the level of detail; then CPU vs GPU on odd
// output and texture sizes for magnifying, minifying and rotated maps, validation layer on.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "celkit/ops/texture_sample.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

using ops::Affine2;
using ops::Exec;
using ops::MipChain;

// Random RGBA texels, deterministic per seed.
ImageF random_texture(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    ImageF t(w, h, 4);
    for (float& v : t.data()) v = u(rng);
    return t;
}

// Smooth structure plus a little noise: what a cartoon texture looks like, and what trilinear
// filtering at 8 bits handles without large steps between levels.
ImageF smooth_texture(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> noise(-0.08f, 0.08f);
    ImageF t(w, h, 4);
    for (int c = 0; c < 4; ++c)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float fx = 2 * std::numbers::pi_v<float> * x / w, fy = 2 * std::numbers::pi_v<float> * y / h;
                t.at(x, y, c) =
                    std::clamp(0.5f + 0.35f * std::sin(2 * fx + c) * std::cos(3 * fy) + noise(rng), 0.0f, 1.0f);
            }
    return t;
}

ImageF centre_coords(int w, int h, float scale = 1.0f)
{
    ImageF c(w, h, 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            c.at(x, y, 0) = scale * (x + 0.5f);
            c.at(x, y, 1) = scale * (y + 0.5f);
        }
    return c;
}

std::array<float, 4> texel(const ImageF& level, int x, int y)
{
    const int w = level.width(), h = level.height();
    x = ((x % w) + w) % w;
    y = ((y % h) + h) % h;
    return {level.at(x, y, 0), level.at(x, y, 1), level.at(x, y, 2), level.at(x, y, 3)};
}

// Independent bilinear: the sum over every texel (and its periodic copies next to the period the
// point is in) of the texel times the tent weight max(0, 1 - |u - centre|) per axis, in level-k texels.
std::array<float, 4> brute_bilinear(const ImageF& level, double u, double v)
{
    std::array<double, 4> acc{};
    const int w = level.width(), h = level.height();
    u -= w * std::floor(u / w);
    v -= h * std::floor(v / h);
    for (int y = -h; y < 2 * h; ++y)
        for (int x = -w; x < 2 * w; ++x) {
            const double wx = std::max(0.0, 1.0 - std::abs(u - (x + 0.5))),
                         wy = std::max(0.0, 1.0 - std::abs(v - (y + 0.5)));
            if (wx * wy == 0.0) continue;
            const auto t = texel(level, x, y);
            for (int c = 0; c < 4; ++c) acc[c] += wx * wy * t[c];
        }
    return {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};
}

void expect_rgba_near(const std::array<float, 4>& a, const std::array<float, 4>& b, float tol, const std::string& what)
{
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], tol) << what << " channel " << c;
}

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

// ---- CPU vs GPU ----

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
