// Vectorization (vector/vectorize.hpp) on segmentations of known shapes: a circle needs few pieces,
// a square keeps its corners and straight sides, outlines thin and thick and tiny dots survive, three
// regions meet at one shared junction, shared chains leave no gap, and a fragment exports alone.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "celkit/segment/extract.hpp"
#include "celkit/vector/quality.hpp"
#include "celkit/vector/vectorize.hpp"
#include "test_vector_util.hpp"

namespace celkit::test {
namespace {

using vector::Bezier;
using vector::Point;

const std::array<float, 3> kInk{0.08f, 0.07f, 0.07f}, kPaper{0.95f, 0.93f, 0.88f}, kRed{0.85f, 0.2f, 0.2f},
    kBlue{0.3f, 0.5f, 0.9f}, kGreen{0.3f, 0.75f, 0.35f};

const vector::Shape* shape_of_region(const vector::VectorImage& v, const segment::Segmentation& s, double x, double y)
{
    const int id = s.labels.at(static_cast<int>(x), static_cast<int>(y));
    for (const auto& sh : v.shapes)
        if (sh.region == id) return &sh;
    return nullptr;
}

std::vector<Bezier> pieces_of(const vector::VectorImage& v, const vector::Shape& s)
{
    std::vector<Bezier> out;
    for (const auto& sub : vector::subpaths(v, s)) out.insert(out.end(), sub.begin(), sub.end());
    return out;
}

vector::VectorImage run(const Drawn& d, vector::VectorParams p = {})
{
    p.outline_colour = vector::outline_colour(d.seg, d.image);
    return vector::vectorize(d.seg, p);
}

double turn_degrees(const Bezier& a, const Bezier& b)
{
    const Point t0 = vector::normalized(a.p3 - (a.line ? a.p0 : a.p2)),
                t1 = vector::normalized((b.line ? b.p3 : b.p1) - b.p0);
    return std::acos(std::clamp(vector::dot(t0, t1), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// The largest distance of the pieces (33 samples each) from the circle.
double distance_from_circle(const std::vector<Bezier>& pieces, double cx, double cy, double r)
{
    double worst = 0.0;
    for (const Bezier& b : pieces)
        for (int i = 0; i <= 32; ++i) {
            const Point p = b.at(i / 32.0);
            worst = std::max(worst, std::abs(std::hypot(p.x - cx, p.y - cy) - r));
        }
    return worst;
}

TEST(Vector, CircleNeedsAFewSmoothPieces)
{
    const double cx = 32.3, cy = 31.7, r = 20.0;
    const Drawn d = draw_shapes(64, 64, [&](double x, double y) { return std::hypot(x - cx, y - cy) < r ? 2 : 1; },
                                {kInk, kPaper, kRed});
    const vector::VectorImage v = run(d);
    ASSERT_EQ(v.shapes.size(), 2u);
    const vector::Shape* disc = shape_of_region(v, d.seg, cx, cy);
    ASSERT_NE(disc, nullptr);
    const std::vector<Bezier> pieces = pieces_of(v, *disc);
    EXPECT_LE(pieces.size(), 8u);
    EXPECT_GE(pieces.size(), 2u);
    EXPECT_LE(distance_from_circle(pieces, cx, cy, r), vector::FitParams{}.tolerance) << "the default tolerance";
    for (std::size_t i = 0; i < pieces.size(); ++i)  // G1 everywhere: a circle has no corner
        EXPECT_LT(turn_degrees(pieces[i], pieces[(i + 1) % pieces.size()]), 2.0) << "joint " << i;
}

TEST(Vector, SquareKeepsCornersAndStraightSides)
{
    const Drawn d = draw_shapes(64, 64, [](double x, double y) { return x > 16 && x < 48 && y > 16 && y < 48 ? 2 : 1; },
                                {kInk, kPaper, kBlue});
    const vector::VectorImage v = run(d);
    const vector::Shape* sq = shape_of_region(v, d.seg, 32, 32);
    ASSERT_NE(sq, nullptr);
    const std::vector<Bezier> pieces = pieces_of(v, *sq);
    ASSERT_EQ(pieces.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        const Bezier& b = pieces[i];
        EXPECT_TRUE(b.line);
        for (double c : {b.p0.x, b.p0.y})
            EXPECT_TRUE(c == 16.0 || c == 48.0) << "corner node at " << b.p0.x << "," << b.p0.y;
        EXPECT_TRUE(b.p0.x == b.p3.x || b.p0.y == b.p3.y) << "axis-aligned side";
        EXPECT_NEAR(turn_degrees(b, pieces[(i + 1) % 4]), 90.0, 1e-6);
    }
}

TEST(Vector, RotatedSquareKeepsCorners)
{
    const double a = 25.0 * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a), half = 14.0;
    const Drawn d = draw_shapes(64, 64,
                                [&](double x, double y) {
                                    const double u = (x - 32) * c + (y - 32) * s, w = -(x - 32) * s + (y - 32) * c;
                                    return std::abs(u) < half && std::abs(w) < half ? 2 : 1;
                                },
                                {kInk, kPaper, kGreen});
    // At the default tolerance, a little below and well above it: a digital straight edge is one line.
    for (double tolerance : {0.05, vector::FitParams{}.tolerance, 0.1, 0.25}) {
        SCOPED_TRACE(tolerance);
        vector::VectorParams params;
        params.fit.tolerance = tolerance;
        const vector::VectorImage v = run(d, params);
        const vector::Shape* sq = shape_of_region(v, d.seg, 32, 32);
        ASSERT_NE(sq, nullptr);
        const std::vector<Bezier> pieces = pieces_of(v, *sq);
        ASSERT_EQ(pieces.size(), 4u);
        for (std::size_t i = 0; i < 4; ++i) {
            EXPECT_TRUE(pieces[i].line);
            EXPECT_NEAR(turn_degrees(pieces[i], pieces[(i + 1) % 4]), 90.0, 5.0);
            double nearest = 1e9;  // the node lies on a true corner
            for (int k = 0; k < 4; ++k) {
                const double u = (k == 0 || k == 3 ? half : -half), w = (k < 2 ? half : -half);
                nearest = std::min(
                    nearest, std::hypot(pieces[i].p0.x - (32 + u * c - w * s), pieces[i].p0.y - (32 + u * s + w * c)));
            }
            EXPECT_LT(nearest, 0.35);
        }
    }
}

// A disc with an outline ring of the given width, on paper.
Drawn ring(double width)
{
    return draw_shapes(64, 64,
                       [=](double x, double y) {
                           const double r = std::hypot(x - 31.6, y - 32.2);
                           return std::abs(r - 18.0) < width / 2 ? 0 : r < 18.0 ? 2 : 1;
                       },
                       {kInk, kPaper, kRed});
}

TEST(Vector, ThinAndThickOutlinesBecomeFilledRings)
{
    for (double width : {1.0, 6.0}) {
        const Drawn d = ring(width);
        const vector::VectorImage v = run(d);
        ASSERT_EQ(v.shapes.size(), 3u) << "width " << width;
        const vector::Shape& outline = v.shapes.back();
        EXPECT_EQ(outline.layer, vector::Layer::outline);
        EXPECT_EQ(outline.loops.size(), 2u) << "outer and inner boundary";
        const vector::Raster r = vector::rasterize(vector::filled_paths(v, true), 64, 64, {});
        double area = 0.0;
        for (float c : r.coverage.data()) area += c;
        EXPECT_NEAR(area, 2 * std::numbers::pi * 18.0 * width, 0.05 * 2 * std::numbers::pi * 18.0 * width);
        const vector::Quality q = vector::measure_quality(v, d.image);
        EXPECT_EQ(q.gap_pixels, 0);
        // Pixels off by > 0.15 lie on edges the fit moved by more than ~0.17 px: within the default
        // tolerance (0.25 px) some do; a tight tolerance brings nearly all edges back.
        EXPECT_LT(q.raster_error, 0.03) << "width " << width;
        vector::VectorParams tight;
        tight.fit.tolerance = 0.15;
        EXPECT_LT(vector::measure_quality(run(d, tight), d.image).raster_error, 0.015) << "width " << width;
    }
}

TEST(Vector, TinyDotsAreKept)
{
    const std::array<double, 4> radii{0.5, 0.75, 1.0, 1.5};
    const Drawn d = draw_shapes(48, 16,
                                [&](double x, double y) {
                                    for (std::size_t i = 0; i < radii.size(); ++i)
                                        if (std::hypot(x - (6.3 + 11.0 * i), y - 8.2) < radii[i]) return 0;
                                    return 1;
                                },
                                {kInk, kPaper});
    const vector::VectorImage v = run(d);
    std::vector<vector::FilledPath> dots = vector::filled_paths(v, true);
    ASSERT_EQ(dots.size(), radii.size());
    std::vector<double> areas;
    for (const vector::FilledPath& dot : dots) {
        const vector::Raster r = vector::rasterize({dot}, 48, 16, {8});
        double area = 0.0;
        for (float c : r.coverage.data()) area += c;
        areas.push_back(area);
    }
    std::sort(areas.begin(), areas.end());
    for (std::size_t i = 0; i < areas.size(); ++i) {
        const double want = std::numbers::pi * radii[i] * radii[i];
        EXPECT_NEAR(areas[i], want, 0.3 * want) << "dot of radius " << radii[i];
    }
}

TEST(Vector, ThreeRegionsShareOneJunction)
{
    const Drawn d = draw_shapes(48, 48,
                                [](double x, double y) {
                                    const double a = std::atan2(y - 24.0, x - 24.0) + std::numbers::pi;  // [0, 2 pi]
                                    return 1 + std::min(2, static_cast<int>(a / (2 * std::numbers::pi / 3)));
                                },
                                {kInk, kRed, kGreen, kBlue});
    const vector::VectorImage v = run(d);
    ASSERT_EQ(v.shapes.size(), 3u);
    for (const vector::Shape& s : v.shapes) {
        bool has = false;
        for (const Bezier& b : pieces_of(v, s)) has = has || (b.p0.x == 24.0 && b.p0.y == 24.0);
        EXPECT_TRUE(has) << "region " << s.region << " passes through the junction";
    }
    // Every chain between two drawn faces is used exactly twice, once each way.
    std::vector<int> forward(v.chains.size()), backward(v.chains.size());
    for (const vector::Shape& s : v.shapes)
        for (const auto& loop : s.loops)
            for (const auto& u : loop) ++(u.reversed ? backward : forward)[static_cast<std::size_t>(u.chain)];
    for (std::size_t i = 0; i < v.chains.size(); ++i) {
        EXPECT_EQ(forward[i], v.chains[i].left >= 0 ? 1 : 0);
        EXPECT_EQ(backward[i], v.chains[i].right >= 0 ? 1 : 0);
    }
    const vector::Quality q = vector::measure_quality(v, d.image);
    EXPECT_EQ(q.gap_pixels, 0);
    EXPECT_LT(q.raster_error, 0.01);
}

TEST(Vector, ManySmallRegionsLeaveNoGap)
{
    // A checkerboard of 3x3 px cells in three colours with rounded dots: junctions of four faces and
    // faces touching only at corners everywhere.
    const Drawn d = draw_shapes(61, 47,
                                [](double x, double y) {
                                    const int cx = static_cast<int>(x / 3.0), cy = static_cast<int>(y / 3.0);
                                    if (std::hypot(x - 3.0 * cx - 1.5, y - 3.0 * cy - 1.5) < 0.7) return 0;
                                    return 1 + (cx + 2 * cy) % 3;
                                },
                                {kInk, kRed, kGreen, kBlue});
    const vector::VectorImage v = run(d);
    const vector::Quality q = vector::measure_quality(v, d.image);
    EXPECT_EQ(q.gap_pixels, 0);
    EXPECT_LT(q.raster_error, 0.05);
}

TEST(Vector, FragmentExportsAlone)
{
    // Two outlined discs; keeping the left one keeps its region and its whole outline (extract's
    // fragment mask), nothing else.
    const Drawn d = draw_shapes(64, 40,
                                [](double x, double y) {
                                    for (double cx : {16.0, 46.0}) {
                                        const double r = std::hypot(x - cx, y - 20.0);
                                        if (std::abs(r - 10.0) < 1.5) return 0;
                                        if (r < 10.0) return cx < 30 ? 2 : 3;
                                    }
                                    return 1;
                                },
                                {kInk, kPaper, kRed, kBlue});
    vector::VectorParams p;
    p.regions = {d.seg.labels.at(16, 20)};
    const segment::Fragment f = segment::extract_fragment(d.seg, p.regions, ops::Exec::cpu());
    p.fragment_mask = &f.dense_mask;
    const vector::VectorImage v = run(d, p);
    ASSERT_EQ(v.shapes.size(), 2u);
    EXPECT_EQ(v.shapes[0].region, p.regions[0]);
    EXPECT_EQ(v.shapes[1].layer, vector::Layer::outline);
    const vector::Raster r = vector::rasterize(vector::filled_paths(v), 64, 40, {});
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 64; ++x) {
            const double dist = std::hypot(x + 0.5 - 16.0, y + 0.5 - 20.0);
            if (dist < 10.5) {
                EXPECT_EQ(r.coverage.at(x, y), 1.0f) << x << "," << y;
            }
            if (dist > 13.0) {
                EXPECT_EQ(r.coverage.at(x, y), 0.0f) << x << "," << y;
            }
        }
    EXPECT_THROW(vector::vectorize(d.seg, {.regions = {99}}), InvalidArgument);
}

// The staircase of the dense grid is noise at the scale of a dense pixel: a tolerance below it must
// follow the circle, not the steps, so the piece count stays small and the curve stays on the circle.
TEST(Vector, TightToleranceFollowsTheShapeNotTheStaircase)
{
    const double cx = 32.3, cy = 31.7, r = 20.0;
    const Drawn d = draw_shapes(64, 64, [&](double x, double y) { return std::hypot(x - cx, y - cy) < r ? 2 : 1; },
                                {kInk, kPaper, kRed});
    for (double tolerance : {0.1, 0.05}) {
        vector::VectorParams p;
        p.fit.tolerance = tolerance;
        const vector::VectorImage v = run(d, p);
        const vector::Shape* disc = shape_of_region(v, d.seg, cx, cy);
        ASSERT_NE(disc, nullptr);
        const std::vector<Bezier> pieces = pieces_of(v, *disc);
        const double worst = distance_from_circle(pieces, cx, cy, r);
        // Measured: 4 and 7 pieces, 0.06 px from the circle; without the low-pass, 33 and 115 pieces.
        EXPECT_LE(pieces.size(), 8u) << "tolerance " << tolerance;
        EXPECT_LE(worst, 0.1) << "tolerance " << tolerance;
    }
}

}  // namespace
}  // namespace celkit::test
