// Beier-Neely metamorphosis and affine maps over a canvas (ops/morph.hpp): the map against its
// closed form for one line pair, identity for equal lines, drawing against analytic images (bilinear
// reads of a linear ramp are exact, so the canvas must hold the ramp at the mapped pixel centres), and
// CPU vs GPU on sizes that are no multiple of the 8 x 8 workgroup.
#include <gtest/gtest.h>

#include <cmath>

#include "celkit/core/error.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/ops/morph.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

using ops::FeatureLinePair;
using ops::InverseWarp;
using ops::Point2;

InverseWarp lines(std::vector<FeatureLinePair> pairs, float perpendicular_scale = 1.0f)
{
    InverseWarp w;
    w.lines = true;
    w.pairs = std::move(pairs);
    w.perpendicular_scale = perpendicular_scale;
    return w;
}

TEST(Morph, EqualLinesAreTheIdentity)
{
    const InverseWarp w = lines({{{10, 10}, {40, 12}, {10, 10}, {40, 12}}, {{5, 50}, {5, 20}, {5, 50}, {5, 20}},
                                 {{60, 60}, {30, 70}, {60, 60}, {30, 70}}});
    for (float y = -20; y < 100; y += 7.3f)
        for (float x = -20; x < 100; x += 6.1f) {
            const Point2 s = ops::inverse_map(w, {}, {x, y});
            EXPECT_NEAR(s[0], x, 2e-4f);
            EXPECT_NEAR(s[1], y, 2e-4f);
        }
}

TEST(Morph, OneLinePairMapsByItsFrame)
{
    // Source line (10,10)-(30,10); canvas line (50,40)-(50,80): rotated 90 degrees and twice as long.
    const FeatureLinePair pair{{10, 10}, {30, 10}, {50, 40}, {50, 80}};
    for (const float scale : {1.0f, 0.5f}) {
        const InverseWarp w = lines({pair}, scale);
        for (float u = -0.5f; u <= 1.5f; u += 0.25f)
            for (float v = -30.0f; v <= 30.0f; v += 7.5f) {
                // Canvas point at parameter u along P'Q' and v pixels across (perp(0, 40) / 40 = (-1, 0)).
                const Point2 x{50.0f - v, 40.0f + 40.0f * u};
                const Point2 s = ops::inverse_map(w, {}, x);
                // Source point: P + u (Q - P) + scale v perp(Q - P) / |Q - P| with perp(20, 0) / 20 = (0, 1).
                EXPECT_NEAR(s[0], 10.0f + 20.0f * u, 1e-4f) << u << " " << v;
                EXPECT_NEAR(s[1], 10.0f + scale * v, 1e-4f) << u << " " << v;
            }
    }
}

// Premultiplied RGBA: rgb linear ramps, alpha 1, `scale` pixels per source unit.
ImageF ramp(int w, int h)
{
    ImageF img(w, h, 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            img.at(x, y, 0) = 0.01f * float(x);
            img.at(x, y, 1) = 0.01f * float(y);
            img.at(x, y, 2) = 0.5f + 0.004f * float(x) - 0.003f * float(y);
            img.at(x, y, 3) = 1.0f;
        }
    return img;
}

TEST(Morph, AffineDrawingReadsTheSourceAtTheMappedPoints)
{
    const int scale = 4;
    const ImageF source = ramp(120, 100);  // 30 x 25 source units
    InverseWarp w;
    const float a = 0.3f, c = std::cos(a), s = std::sin(a);
    w.affine = {c, -s, 12.0f, s, c, 3.0f};  // a rotation and a shift
    ImageF canvas(37, 29, 4);
    ops::MorphParams params;
    params.supersample = 3;
    ops::morph_over_cpu(source, float(scale), w, params, canvas);
    int checked = 0;
    for (int y = 0; y < canvas.height(); ++y)
        for (int x = 0; x < canvas.width(); ++x) {
            // The mean of the sub-pixel samples of a linear function: its value at the mapped centre.
            const Point2 src = ops::inverse_map(w, params, {float(x) + 0.5f, float(y) + 0.5f});
            const float tx = src[0] * scale - 0.5f, ty = src[1] * scale - 0.5f;
            const float reach = 1.5f * scale;  // sub-pixel samples lie within ~0.5 px of the centre
            if (tx < reach || ty < reach || tx > 119 - reach || ty > 99 - reach) continue;
            EXPECT_NEAR(canvas.at(x, y, 0), 0.01f * tx, 2e-5f);
            EXPECT_NEAR(canvas.at(x, y, 1), 0.01f * ty, 2e-5f);
            EXPECT_NEAR(canvas.at(x, y, 2), 0.5f + 0.004f * tx - 0.003f * ty, 2e-5f);
            EXPECT_NEAR(canvas.at(x, y, 3), 1.0f, 1e-6f);
            ++checked;
        }
    EXPECT_GT(checked, 200);
}

TEST(Morph, DrawsOverTheCanvasAndLeavesItOutsideTheSource)
{
    ImageF source(8, 8, 4);
    for (int y = 2; y < 6; ++y)
        for (int x = 2; x < 6; ++x) {
            source.at(x, y, 0) = 0.5f;  // premultiplied: red 1 at alpha 0.5
            source.at(x, y, 3) = 0.5f;
        }
    ImageF canvas(8, 8, 4, 0.25f);
    ops::morph_over_cpu(source, 1.0f, InverseWarp{}, {}, canvas);
    // Inside the square's interior (away from its bilinear edge): 0.5 + 0.5 * 0.25.
    EXPECT_NEAR(canvas.at(3, 3, 0), 0.625f, 1e-6f);
    EXPECT_NEAR(canvas.at(3, 3, 1), 0.125f, 1e-6f);
    EXPECT_NEAR(canvas.at(3, 3, 3), 0.625f, 1e-6f);
    EXPECT_EQ(canvas.at(0, 7, 1), 0.25f);  // beyond the source's reach: untouched
}

TEST(Morph, RejectsBadArguments)
{
    ImageF rgba(4, 4, 4), rgb(4, 4, 3);
    EXPECT_THROW(ops::morph_over_cpu(rgb, 1.0f, {}, {}, rgba), InvalidArgument);
    EXPECT_THROW(ops::morph_over_cpu(rgba, 0.0f, {}, {}, rgba), InvalidArgument);
    EXPECT_THROW(ops::morph_over_cpu(rgba, 1.0f, lines({}), {}, rgba), InvalidArgument);
    EXPECT_THROW(ops::morph_over_cpu(rgba, 1.0f, lines({{{1, 1}, {1, 1}, {0, 0}, {1, 0}}}), {}, rgba), InvalidArgument);
    ops::MorphParams p;
    p.b = 3.0f;
    EXPECT_THROW(ops::morph_over_cpu(rgba, 1.0f, {}, p, rgba), InvalidArgument);
}

class MorphConformance : public GpuTest {};

TEST_F(MorphConformance, GpuMatchesCpu)
{
    const ImageF source = [] {
        ImageF img(133, 91, 4);  // premultiplied with a soft-edged disc of alpha
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const float a = std::clamp(40.0f - std::hypot(float(x) - 66.0f, float(y) - 45.0f), 0.0f, 1.0f);
                img.at(x, y, 0) = a * (0.5f + 0.5f * std::sin(0.1f * float(x)));
                img.at(x, y, 1) = a * (0.5f + 0.5f * std::cos(0.13f * float(y)));
                img.at(x, y, 2) = a * 0.3f;
                img.at(x, y, 3) = a;
            }
        return img;
    }();
    InverseWarp affine;
    affine.affine = {0.9f, 0.2f, 3.0f, -0.25f, 1.1f, 5.0f};
    const InverseWarp warp = lines({{{10, 8}, {25, 12}, {30, 20}, {52, 22}}, {{25, 12}, {28, 20}, {52, 22}, {50, 40}},
                                    {{5, 20}, {6, 5}, {20, 45}, {22, 25}}},
                                   0.7f);
    for (const InverseWarp* w : {static_cast<const InverseWarp*>(&affine), &warp}) {
        ImageF cpu(61, 53, 4, 0.1f);
        ops::MorphParams params;
        params.supersample = 3;
        ops::morph_over_cpu(source, 2.0f, *w, params, cpu);
        gpu::Recorder rec(context());
        gpu::GpuImage src(context(), source.width(), source.height(), 4), canvas(context(), 61, 53, 4);
        gpu::upload(rec, src, source);
        gpu::upload(rec, canvas, ImageF(61, 53, 4, 0.1f));
        ops::morph_over_gpu(rec, src, 2.0f, *w, params, canvas);
        ImageF gpu_out;
        gpu::download(rec, canvas, gpu_out);
        rec.submit();
        float worst = 0.0f;
        for (std::size_t i = 0; i < cpu.data().size(); ++i) worst = std::max(worst, std::abs(cpu.data()[i] - gpu_out.data()[i]));
        EXPECT_LT(worst, 1e-4f) << (w->lines ? "lines" : "affine");
    }
}

}  // namespace
}  // namespace celkit::test
