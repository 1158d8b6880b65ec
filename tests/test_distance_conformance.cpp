// GPU distance transforms against brute force and the CPU reference, validation layer on: the exact
// EDT must match to 1e-3 px (it is exact: squared distances are integers), the nearest feature must
// be a feature at exactly that distance, and jump flooding's error rate on line art is measured and
// bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "celkit/gpu/context.hpp"
#include "celkit/ops/distance.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

using ops::DistanceMethod;
using ops::DistanceParams;

ImageU8 random_mask(int w, int h, double density, unsigned seed)
{
    std::mt19937 rng(seed);
    std::bernoulli_distribution feature(density);
    ImageU8 m(w, h, 1);
    for (auto& v : m.data()) v = feature(rng) ? 1 : 0;
    return m;
}

// Line art: circles and strokes 1-3 px wide, like a scanned drawing's dark lines.
ImageU8 line_art(int w, int h)
{
    ImageU8 m(w, h, 1);
    const float s = static_cast<float>(std::min(w, h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            bool on = false;
            for (int k = 0; k < 6; ++k) {
                const float cx = w * (0.2f + 0.13f * k), cy = h * (0.3f + 0.08f * (k % 4)), r = s * (0.08f + 0.03f * k);
                const float d = std::hypot(x - cx, y - cy);
                on = on || std::abs(d - r) < 0.5f + 0.5f * (k % 3);
            }
            on = on || std::abs(y - (0.8f * h + 0.1f * x)) < 1.0f || (x % 97 == 5 && y > h / 2);
            m.at(x, y) = on ? 1 : 0;
        }
    return m;
}

// Brute force: min over all features, with the sign convention of ops/distance.hpp.
ImageF brute_force(const ImageU8& m, bool signed_distance)
{
    ImageF d(m.width(), m.height(), 1);
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) {
            const bool inside = m.at(x, y) != 0;
            const bool look_for = signed_distance ? !inside : true;
            double best = INFINITY;
            for (int v = 0; v < m.height(); ++v)
                for (int u = 0; u < m.width(); ++u)
                    if ((m.at(u, v) != 0) == look_for) best = std::min(best, std::hypot(double(u - x), double(v - y)));
            d.at(x, y) = signed_distance && inside ? -float(best) : float(best);
        }
    return d;
}

// Every nearest entry is a pixel of the right set at exactly |distance| from p.
void expect_nearest_consistent(const ImageU8& m, const ops::DistanceResult& r, bool signed_distance, float tol)
{
    ASSERT_EQ(r.nearest.channels(), 2);
    int bad = 0;
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) {
            const int u = int(r.nearest.at(x, y, 0)), v = int(r.nearest.at(x, y, 1));
            const bool inside = m.at(x, y) != 0;
            const bool want_feature = !(signed_distance && inside);
            const bool ok = u >= 0 && v >= 0 && u < m.width() && v < m.height() && (m.at(u, v) != 0) == want_feature &&
                            std::abs(std::hypot(float(u - x), float(v - y)) - std::abs(r.distance.at(x, y))) <= tol;
            bad += ok ? 0 : 1;
        }
    EXPECT_EQ(bad, 0);
}

float max_abs_diff(const ImageF& a, const ImageF& b)
{
    float worst = 0.0f;
    for (std::size_t i = 0; i < a.data().size(); ++i) {
        const float x = a.data()[i], y = b.data()[i];
        if (std::isinf(x) && std::isinf(y) && (x > 0) == (y > 0)) continue;
        worst = std::max(worst, std::isnan(x) ? INFINITY : std::abs(x - y));
    }
    return worst;
}

class DistanceGpu : public GpuTest {};

TEST_F(DistanceGpu, ExactMatchesBruteForce)
{
    struct Case {
        int w, h;
        double density;
    };
    for (const Case& c : {Case{1, 1, 1.0}, Case{1, 37, 0.1}, Case{41, 1, 0.1}, Case{13, 7, 0.3}, Case{65, 33, 0.01},
                          Case{40, 70, 0.05}, Case{9, 9, 1.0}}) {
        SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h) + " density " + std::to_string(c.density));
        ImageU8 m = random_mask(c.w, c.h, c.density, 5u + c.w);
        if (std::none_of(m.data().begin(), m.data().end(), [](auto v) { return v != 0; })) m.data()[0] = 1;
        const auto r = ops::distance_transform_gpu(m, {}, context());
        EXPECT_LE(max_abs_diff(r.distance, brute_force(m, false)), 1e-3f);
        expect_nearest_consistent(m, r, false, 1e-3f);
    }
}

TEST_F(DistanceGpu, SignedMatchesBruteForce)
{
    ImageU8 m(37, 29, 1);
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) m.at(x, y) = std::hypot(x - 15.0, y - 13.0) < 9.0 ? 1 : 0;
    const DistanceParams params{.signed_distance = true};
    const auto r = ops::distance_transform_gpu(m, params, context());
    EXPECT_LE(max_abs_diff(r.distance, brute_force(m, true)), 1e-3f);
    expect_nearest_consistent(m, r, true, 1e-3f);
}

TEST_F(DistanceGpu, SinglePointIsAnalytic)
{
    ImageU8 m(101, 67, 1);
    m.at(70, 20) = 1;
    const auto r = ops::distance_transform_gpu(m, {}, context());
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) {
            ASSERT_NEAR(r.distance.at(x, y), std::hypot(x - 70.0, y - 20.0), 1e-3);
            ASSERT_EQ(r.nearest.at(x, y, 0), 70.0f);
            ASSERT_EQ(r.nearest.at(x, y, 1), 20.0f);
        }
}

TEST_F(DistanceGpu, ExactMatchesCpuOnLineArt)
{
    const ImageU8 m = line_art(720, 576);
    const auto gpu = ops::distance_transform_gpu(m, {}, context());
    const auto cpu = ops::distance_transform_cpu(m, {});
    EXPECT_LE(max_abs_diff(gpu.distance, cpu.distance), 1e-3f);
    expect_nearest_consistent(m, gpu, false, 1e-3f);
    const DistanceParams signed_params{.signed_distance = true};
    const auto gs = ops::distance_transform_gpu(m, signed_params, context());
    const auto cs = ops::distance_transform_cpu(m, signed_params);
    EXPECT_LE(max_abs_diff(gs.distance, cs.distance), 1e-3f);
}

TEST_F(DistanceGpu, JumpFloodingErrorIsSmallOnLineArt)
{
    const ImageU8 m = line_art(720, 576);
    const auto exact = ops::distance_transform_cpu(m, {});
    const auto jfa = ops::distance_transform_gpu(m, {.method = DistanceMethod::jfa}, context());
    std::size_t off = 0;
    float worst = 0.0f;
    for (std::size_t i = 0; i < m.data().size(); ++i) {
        const float e = jfa.distance.data()[i] - exact.distance.data()[i];
        EXPECT_GE(e, -1e-3f);  // a seed's distance is never below the true minimum
        off += e > 0.5f ? 1 : 0;
        worst = std::max(worst, e);
    }
    const double rate = double(off) / double(m.data().size());
    RecordProperty("jfa_rate_off_by_0.5px", std::to_string(rate));
    RecordProperty("jfa_max_error_px", std::to_string(worst));
    std::printf("JFA+1 on 720x576 line art: %.4f%% of pixels off by > 0.5 px, max error %.3f px\n", 100.0 * rate, worst);
    EXPECT_LT(rate, 1e-3);  // < 0.1 % of pixels
    EXPECT_LT(worst, 3.0f);
    expect_nearest_consistent(m, jfa, false, 1e-3f);  // jfa's nearest is a feature at the reported distance
}

TEST_F(DistanceGpu, EmptyFeatureSets)
{
    ImageU8 none(17, 5, 1);
    EXPECT_THROW(ops::distance_transform_gpu(none, {}, context()), InvalidArgument);
    const auto r = ops::distance_transform_gpu(none, {.allow_empty = true}, context());
    for (float v : r.distance.data()) EXPECT_TRUE(std::isinf(v) && v > 0);
    for (float v : r.nearest.data()) EXPECT_EQ(v, -1.0f);
    ImageU8 all(17, 5, 1, 1);
    const auto z = ops::distance_transform_gpu(all, {}, context());
    for (float v : z.distance.data()) EXPECT_EQ(v, 0.0f);
    EXPECT_THROW(ops::distance_transform_gpu(all, {.signed_distance = true}, context()), InvalidArgument);
}

}  // namespace
}  // namespace celkit::test
