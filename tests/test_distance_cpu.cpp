// CPU distance transforms against independent expectations: brute force O(N * F) minima over the
// feature pixels (Euclidean for the exact transform, the 5-7-11 chamfer norm for chamfer), analytic
// cases (one pixel, a line, a disc), nearest-feature consistency, the signed convention, empty feature
// sets, the feature-set helpers and the validation messages.
//
// Chamfer 5-7-11 (divided by 5) against Euclidean: exact along the axes, 1.4 on diagonals (-1.0%), 2.2
// on knight moves (-1.6%), at most +1.98% in direction (5, 1); so within [-1.6%, +2.0%] everywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "celkit/ops/distance.hpp"

namespace celkit::ops {
namespace {

ImageU8 random_features(int w, int h, double density, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    ImageU8 f(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) f.at(x, y) = unit(rng) < density ? 1 : 0;
    f.at(static_cast<int>(seed % static_cast<unsigned>(w)), h / 2) = 1;  // never empty
    return f;
}

// Brute-force min over the sites {(f != 0) == site_value} of `norm(dx, dy)`; inf without sites.
template <typename Norm>
std::vector<double> brute_force(const ImageU8& f, bool site_value, Norm norm)
{
    const int w = f.width(), h = f.height();
    std::vector<std::pair<int, int>> sites;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if ((f.at(x, y) != 0) == site_value) sites.emplace_back(x, y);
    std::vector<double> out(static_cast<std::size_t>(w) * h, std::numeric_limits<double>::infinity());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (auto [sx, sy] : sites)
                out[static_cast<std::size_t>(y) * w + x] =
                    std::min(out[static_cast<std::size_t>(y) * w + x], norm(std::abs(x - sx), std::abs(y - sy)));
    return out;
}

double euclid(int dx, int dy)
{
    return std::sqrt(double(dx) * dx + double(dy) * dy);
}

// The 5-7-11 chamfer norm / 5: cheapest sum of axial, diagonal and knight steps.
double chamfer_norm(int dx, int dy)
{
    const int a = std::max(dx, dy), b = std::min(dx, dy);
    return (a >= 2 * b ? 5.0 * a + b : 4.0 * a + 3.0 * b) / 5.0;
}

DistanceParams params(DistanceMethod method = DistanceMethod::exact, bool signed_distance = false, bool nearest = true)
{
    DistanceParams p;
    p.method = method;
    p.signed_distance = signed_distance;
    p.nearest = nearest;
    return p;
}

// |nearest(p) - p| equals the distance, and nearest(p) is a site.
void expect_nearest_consistent(const ImageU8& f, const DistanceResult& r, bool signed_distance)
{
    ASSERT_EQ(r.nearest.channels(), 2);
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x) {
            const int nx = static_cast<int>(r.nearest.at(x, y, 0)), ny = static_cast<int>(r.nearest.at(x, y, 1));
            ASSERT_EQ(float(nx), r.nearest.at(x, y, 0));
            ASSERT_TRUE(nx >= 0 && ny >= 0 && nx < f.width() && ny < f.height()) << x << "," << y;
            const bool inside = signed_distance && f.at(x, y) != 0;
            EXPECT_EQ(f.at(nx, ny) != 0, !inside) << "nearest of " << x << "," << y << " is not a site";
            EXPECT_NEAR(std::abs(r.distance.at(x, y)), euclid(x - nx, y - ny), 1e-5) << x << "," << y;
        }
}

struct Case {
    int w, h;
    double density;
};

TEST(DistanceCpu, ExactMatchesBruteForce)
{
    const std::vector<Case> cases{{1, 1, 1.0},  {1, 17, 0.01}, {23, 1, 0.3},   {1, 9, 1.0},   {13, 7, 0.01},
                                  {13, 7, 0.3}, {13, 7, 1.0},  {40, 33, 0.01}, {40, 33, 0.3}, {40, 33, 1.0}};
    unsigned seed = 1;
    for (const Case& c : cases) {
        const ImageU8 f = random_features(c.w, c.h, c.density, seed++);
        const auto expected = brute_force(f, true, euclid);
        const DistanceResult r = distance_transform_cpu(f, params());
        ASSERT_EQ(r.distance.width(), c.w);
        ASSERT_EQ(r.distance.channels(), 1);
        for (std::size_t i = 0; i < expected.size(); ++i)
            ASSERT_NEAR(r.distance.data()[i], expected[i], 1e-5 * (1.0 + expected[i]))
                << c.w << "x" << c.h << " density " << c.density << " pixel " << i;
        expect_nearest_consistent(f, r, false);
    }
}

TEST(DistanceCpu, SignedMatchesBruteForce)
{
    for (const Case& c : std::vector<Case>{{1, 2, 0.5}, {13, 7, 0.3}, {40, 33, 0.5}, {31, 29, 0.02}}) {
        ImageU8 f = random_features(c.w, c.h, c.density, 7);
        f.at(0, 0) = 0;  // at least one non-feature pixel
        const auto out = brute_force(f, true, euclid), in = brute_force(f, false, euclid);
        const DistanceResult r = distance_transform_cpu(f, params(DistanceMethod::exact, true));
        for (int y = 0; y < c.h; ++y)
            for (int x = 0; x < c.w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * c.w + x;
                const double expected = f.at(x, y) ? -in[i] : out[i];
                ASSERT_NEAR(r.distance.at(x, y), expected, 1e-5 * (1.0 + std::abs(expected))) << x << "," << y;
                EXPECT_TRUE(f.at(x, y) ? r.distance.at(x, y) <= -1.0f : r.distance.at(x, y) >= 1.0f);
            }
        expect_nearest_consistent(f, r, true);
    }
}

TEST(DistanceCpu, SingleFeaturePixel)
{
    ImageU8 f(37, 21, 1);
    const int fx = 30, fy = 4;
    f.at(fx, fy) = 1;
    const DistanceResult r = distance_transform_cpu(f, params());
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x) {
            ASSERT_NEAR(r.distance.at(x, y), euclid(x - fx, y - fy), 1e-6 * (1.0 + euclid(x - fx, y - fy)));
            ASSERT_EQ(r.nearest.at(x, y, 0), float(fx));
            ASSERT_EQ(r.nearest.at(x, y, 1), float(fy));
        }
    EXPECT_EQ(r.distance.at(fx, fy), 0.0f);
}

TEST(DistanceCpu, HorizontalLine)
{
    ImageU8 f(50, 31, 1);
    const int y0 = 11;
    for (int x = 0; x < f.width(); ++x) f.at(x, y0) = 1;
    const DistanceResult r = distance_transform_cpu(f, params());
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x) {
            ASSERT_EQ(r.distance.at(x, y), float(std::abs(y - y0)));
            ASSERT_EQ(r.nearest.at(x, y, 0), float(x));  // straight down/up is the unique nearest
            ASSERT_EQ(r.nearest.at(x, y, 1), float(y0));
        }
}

TEST(DistanceCpu, FilledCircleSigned)
{
    const int n = 81;
    const double cx = 40.3, cy = 39.6, radius = 22.0;
    ImageU8 f(n, n, 1);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) f.at(x, y) = std::hypot(x - cx, y - cy) <= radius ? 1 : 0;
    const DistanceResult r = distance_transform_cpu(f, params(DistanceMethod::exact, true));
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const double rd = std::hypot(x - cx, y - cy), d = r.distance.at(x, y);
            if (f.at(x, y)) {
                ASSERT_LT(d, 0.0);
                EXPECT_NEAR(d, rd - radius, 1.5) << x << "," << y;  // discretisation of the boundary
            } else {
                ASSERT_GT(d, 0.0);
                EXPECT_NEAR(d, rd - radius, 1.0) << x << "," << y;
            }
        }
    expect_nearest_consistent(f, r, true);
}

TEST(DistanceCpu, SignedBoundaryValues)
{
    ImageU8 f(9, 9, 1);
    for (int y = 3; y <= 5; ++y)
        for (int x = 3; x <= 5; ++x) f.at(x, y) = 1;
    const DistanceResult r = distance_transform_cpu(f, params(DistanceMethod::exact, true));
    EXPECT_EQ(r.distance.at(3, 4), -1.0f);  // feature next to a non-feature
    EXPECT_EQ(r.distance.at(2, 4), 1.0f);   // non-feature next to a feature
    EXPECT_EQ(r.distance.at(4, 4), -2.0f);  // centre of the 3x3 block
    EXPECT_NEAR(r.distance.at(0, 0), euclid(3, 3), 1e-6);
    const DistanceResult u = distance_transform_cpu(f, params());
    EXPECT_EQ(u.distance.at(4, 4), 0.0f);
    EXPECT_EQ(u.nearest.at(4, 4, 0), 4.0f);
    EXPECT_EQ(u.nearest.at(4, 4, 1), 4.0f);
}

TEST(DistanceCpu, NoFeature)
{
    const ImageU8 f(6, 4, 1);
    for (DistanceMethod m : {DistanceMethod::exact, DistanceMethod::chamfer}) {
        try {
            distance_transform_cpu(f, params(m));
            FAIL() << "no error";
        } catch (const InvalidArgument& e) {
            EXPECT_NE(std::string(e.what()).find("no feature pixel"), std::string::npos) << e.what();
        }
        DistanceParams p = params(m, true);
        p.allow_empty = true;
        const DistanceResult r = distance_transform_cpu(f, p);
        for (float v : r.distance.data()) EXPECT_EQ(v, std::numeric_limits<float>::infinity());
        for (float v : r.nearest.data()) EXPECT_EQ(v, -1.0f);
    }
}

TEST(DistanceCpu, AllFeatures)
{
    const ImageU8 f(5, 3, 1, 1);
    const DistanceResult u = distance_transform_cpu(f, params());
    for (float v : u.distance.data()) EXPECT_EQ(v, 0.0f);
    EXPECT_THROW(distance_transform_cpu(f, params(DistanceMethod::exact, true)), InvalidArgument);
    DistanceParams p = params(DistanceMethod::exact, true);
    p.allow_empty = true;
    const DistanceResult s = distance_transform_cpu(f, p);
    for (float v : s.distance.data()) EXPECT_EQ(v, -std::numeric_limits<float>::infinity());
    for (float v : s.nearest.data()) EXPECT_EQ(v, -1.0f);
}

TEST(DistanceCpu, NearestOptional)
{
    const ImageU8 f = random_features(17, 5, 0.1, 3);
    const DistanceResult r = distance_transform_cpu(f, params(DistanceMethod::exact, false, false));
    EXPECT_TRUE(r.nearest.empty());
    EXPECT_EQ(r.distance.width(), 17);
}

TEST(DistanceCpu, ChamferMatchesChamferNormAndBound)
{
    unsigned seed = 11;
    for (const Case& c : std::vector<Case>{{1, 1, 1.0}, {1, 12, 0.1}, {13, 7, 0.05}, {64, 48, 0.003}, {40, 33, 0.3}}) {
        const ImageU8 f = random_features(c.w, c.h, c.density, seed++);
        const auto exact_chamfer = brute_force(f, true, chamfer_norm);
        const auto exact = brute_force(f, true, euclid);
        const DistanceResult r = distance_transform_cpu(f, params(DistanceMethod::chamfer));
        for (int y = 0; y < c.h; ++y)
            for (int x = 0; x < c.w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * c.w + x;
                const double d = r.distance.at(x, y);
                ASSERT_NEAR(d, exact_chamfer[i], 1e-5 * (1.0 + d)) << c.w << "x" << c.h << " at " << x << "," << y;
                ASSERT_GE(d, exact[i] * (1.0 - 0.017) - 1e-5);
                ASSERT_LE(d, exact[i] * (1.0 + 0.020) + 1e-5);
                // The nearest travels with the value: a feature at chamfer distance d.
                const int nx = static_cast<int>(r.nearest.at(x, y, 0)), ny = static_cast<int>(r.nearest.at(x, y, 1));
                ASSERT_NE(f.at(nx, ny), 0);
                ASSERT_NEAR(chamfer_norm(std::abs(x - nx), std::abs(y - ny)), d, 1e-5 * (1.0 + d));
            }
    }
}

TEST(DistanceCpu, ChamferSigned)
{
    ImageU8 f = random_features(30, 20, 0.5, 5);
    f.at(0, 0) = 0;
    const auto out = brute_force(f, true, chamfer_norm), in = brute_force(f, false, chamfer_norm);
    const DistanceResult r = distance_transform_cpu(f, params(DistanceMethod::chamfer, true));
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 30; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * 30 + x;
            ASSERT_NEAR(r.distance.at(x, y), f.at(x, y) ? -in[i] : out[i], 1e-5 * (1.0 + out[i] + in[i]));
        }
}

TEST(DistanceCpu, LargeImageSpotChecks)
{
    // Far features: squared distances well beyond float precision stay exact in the double path.
    ImageU8 f(3000, 2, 1);
    f.at(0, 0) = 1;
    const DistanceResult r = distance_transform_cpu(f, params());
    EXPECT_FLOAT_EQ(r.distance.at(2999, 1), float(euclid(2999, 1)));
    EXPECT_EQ(r.nearest.at(2999, 1, 0), 0.0f);
}

TEST(DistanceCpu, FeaturesBelow)
{
    ImageF grey(3, 1, 1);
    grey.at(0, 0) = 0.2f;
    grey.at(1, 0) = 0.5f;
    grey.at(2, 0) = 0.9f;
    const ImageU8 f = features_below(grey, 0.5f);
    EXPECT_EQ(f.channels(), 1);
    EXPECT_EQ(f.at(0, 0), 1);
    EXPECT_EQ(f.at(1, 0), 0);  // strictly below
    EXPECT_EQ(f.at(2, 0), 0);
    EXPECT_EQ(features_below(grey, 1.0f).at(2, 0), 1);
    EXPECT_EQ(features_below(grey, 0.0f).at(0, 0), 0);

    ImageF rgba(2, 1, 4, 0.0f);  // black: pixel 0 opaque, pixel 1 transparent (white paper)
    rgba.at(0, 0, 3) = 1.0f;
    const ImageU8 g = features_below(rgba, 0.5f);
    EXPECT_EQ(g.at(0, 0), 1);
    EXPECT_EQ(g.at(1, 0), 0);

    for (float t : {-0.1f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
        try {
            features_below(grey, t);
            FAIL() << "threshold " << t << " accepted";
        } catch (const InvalidArgument& e) {
            EXPECT_NE(std::string(e.what()).find("threshold"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(features_below(ImageF{}, 0.5f), InvalidArgument);
}

TEST(DistanceCpu, FeaturesNonzero)
{
    ImageF m(3, 1, 2);
    m.at(1, 0, 1) = 0.25f;
    m.at(2, 0, 0) = -1.0f;
    const ImageU8 f = features_nonzero(m);
    EXPECT_EQ(f.channels(), 1);
    EXPECT_EQ(f.at(0, 0), 0);
    EXPECT_EQ(f.at(1, 0), 1);
    EXPECT_EQ(f.at(2, 0), 1);
    EXPECT_THROW(features_nonzero(ImageF{}), InvalidArgument);
}

TEST(DistanceCpu, Validation)
{
    EXPECT_EQ(parse_distance_method("exact"), DistanceMethod::exact);
    EXPECT_EQ(parse_distance_method("jfa"), DistanceMethod::jfa);
    EXPECT_EQ(parse_distance_method("chamfer"), DistanceMethod::chamfer);
    for (DistanceMethod m : {DistanceMethod::exact, DistanceMethod::jfa, DistanceMethod::chamfer})
        EXPECT_EQ(parse_distance_method(distance_method_name(m)), m);
    try {
        parse_distance_method("manhattan");
        FAIL() << "no error";
    } catch (const InvalidArgument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("manhattan"), std::string::npos) << msg;
        EXPECT_NE(msg.find("exact, jfa, chamfer"), std::string::npos) << msg;
    }
    const ImageU8 f(4, 4, 1, 1);
    auto message = [](auto&& f_) {
        try {
            f_();
        } catch (const InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message([&] { distance_transform_cpu(f, params(DistanceMethod::jfa)); }).find("GPU"), std::string::npos);
    EXPECT_NE(message([&] { distance_transform(f, params(DistanceMethod::jfa), Exec::cpu()); }).find("GPU"),
              std::string::npos);
    EXPECT_NE(message([&] { distance_transform_cpu(ImageU8(4, 4, 2), params()); }).find("1 channel"),
              std::string::npos);
    EXPECT_NE(message([&] { distance_transform_cpu(ImageU8{}, params()); }).find("empty"), std::string::npos);
    const Exec gpu_without_context{Backend::gpu, nullptr, nullptr};
    EXPECT_NE(message([&] { distance_transform(f, params(), gpu_without_context); }).find("context"),
              std::string::npos);
    EXPECT_NE(message([&] {
                  distance_transform(f, params(DistanceMethod::chamfer), gpu_without_context);
              }).find("chamfer runs on the CPU"),
              std::string::npos);
    // Dispatch: the CPU path of distance_transform is distance_transform_cpu.
    const ImageU8 g = random_features(9, 8, 0.1, 2);
    const auto a = distance_transform(g, params(), Exec::cpu()), b = distance_transform_cpu(g, params());
    EXPECT_TRUE(std::equal(a.distance.data().begin(), a.distance.data().end(), b.distance.data().begin()));
}

}  // namespace
}  // namespace celkit::ops
