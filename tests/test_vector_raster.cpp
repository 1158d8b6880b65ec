// The rasterizer of the vectorization quality measure (vector/raster.hpp) against exact areas, and the
// SVG output (vector/svg.hpp): well-formed XML whose paths, read back, rasterize to the same image
// without gaps; end to end on a segmented cartoon, the rasterized SVG matches the input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../tools/segment_cartoon.hpp"
#include "celkit/vector/quality.hpp"
#include "celkit/vector/svg.hpp"
#include "test_util.hpp"
#include "test_vector_util.hpp"

namespace celkit::test {
namespace {

using vector::Bezier;
using vector::Point;

std::vector<Bezier> polygon(std::initializer_list<Point> pts)
{
    std::vector<Point> p(pts);
    std::vector<Bezier> out;
    for (std::size_t i = 0; i < p.size(); ++i) out.push_back(vector::line_piece(p[i], p[(i + 1) % p.size()]));
    return out;
}

double area(const ImageF& coverage)
{
    double a = 0.0;
    for (float c : coverage.data()) a += c;
    return a;
}

TEST(VectorRaster, SquareAndHoleAreasAreExact)
{
    // Edges on multiples of 1/4 px: 4x4 samples measure the area exactly.
    vector::FilledPath p{
        {polygon({{1.25, 1.5}, {9.75, 1.5}, {9.75, 8.0}, {1.25, 8.0}}), polygon({{3, 3}, {5, 3}, {5, 5}, {3, 5}})},
        {1, 0, 0},
        vector::FillRule::evenodd};
    vector::Raster r = vector::rasterize({p}, 12, 10, {});
    EXPECT_DOUBLE_EQ(area(r.coverage), 8.5 * 6.5 - 4.0);
    EXPECT_EQ(r.coverage.at(4, 4), 0.0f);
    EXPECT_EQ(r.gap_pixels, 120 - (7 * 6 - 4));  // pixels not fully covered
    p.rule = vector::FillRule::nonzero;          // same orientation: the hole fills under non-zero
    r = vector::rasterize({p}, 12, 10, {});
    EXPECT_DOUBLE_EQ(area(r.coverage), 8.5 * 6.5);
}

TEST(VectorRaster, CircleAreaAndPaintOrder)
{
    // Four cubic quarter arcs (handle 0.5523 r): area pi r^2 within the arcs' 0.03% radial error.
    const double r = 7.0, cx = 10.0, cy = 9.0, k = 0.5522847498 * r;
    std::vector<Bezier> circle;
    const Point dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    for (int i = 0; i < 4; ++i) {
        const Point a = dirs[i], b = dirs[(i + 1) % 4], c{cx, cy};
        circle.push_back({c + r * a, c + r * a + k * b, c + r * b + k * a, c + r * b, false});
    }
    const vector::FilledPath back{{polygon({{0, 0}, {20, 0}, {20, 18}, {0, 18}})}, {0, 0, 1}};
    const vector::FilledPath disc{{circle}, {1, 0, 0}};
    const vector::Raster out = vector::rasterize({back, disc}, 20, 18, {16});
    double red = 0.0;
    for (float v : out.colour.plane(0)) red += v;
    EXPECT_NEAR(red, std::numbers::pi * r * r, 0.01 * r * r);
    EXPECT_EQ(out.gap_pixels, 0);
    EXPECT_FLOAT_EQ(out.colour.at(10, 9, 0), 1.0f);  // the later path is on top
}

TEST(VectorSvg, IsWellFormedAndReadsBackToTheSameRaster)
{
    const Drawn d = draw_shapes(40, 30,
                                [](double x, double y) {
                                    const double r = std::hypot(x - 15.3, y - 14.8);
                                    if (std::abs(r - 9.0) < 1.0) return 0;
                                    return r < 9.0 ? 2 : (x > 30 && y > 8 && y < 22 ? 3 : 1);
                                },
                                {{0.1f, 0.1f, 0.1f}, {0.9f, 0.9f, 0.85f}, {0.8f, 0.3f, 0.2f}, {0.2f, 0.4f, 0.9f}});
    vector::VectorParams p;
    p.outline_colour = vector::outline_colour(d.seg, d.image);
    const vector::VectorImage v = vector::vectorize(d.seg, p);
    const std::string svg = vector::to_svg(v);
    EXPECT_EQ(xml_error(svg), "") << svg.substr(0, 400);
    EXPECT_NE(svg.find("viewBox=\"0 0 40 30\""), std::string::npos);
    for (const char* g : {"<g id=\"background\">", "<g id=\"foreground\">", "<g id=\"outlines\">"})
        EXPECT_NE(svg.find(g), std::string::npos) << g;
    EXPECT_NE(xml_error("<svg><g></svg>"), "");  // the checker itself catches a bad nesting
    EXPECT_NE(xml_error("<svg a=\"1\" a=\"2\"/>"), "");

    const std::vector<vector::FilledPath> read = read_svg_paths(svg);
    ASSERT_EQ(read.size(), v.shapes.size());
    const vector::Raster from_file = vector::rasterize(read, 40, 30, {});
    const vector::Raster from_memory = vector::rasterize(vector::filled_paths(v), 40, 30, {});
    EXPECT_EQ(from_file.gap_pixels, 0);
    EXPECT_TRUE(images_near(from_file.coverage, from_memory.coverage, 0.0f, 0.0f));
    EXPECT_TRUE(images_near(from_file.colour, from_memory.colour, 0.6f / 255.0f, 0.0f));  // 8-bit fills
}

TEST(VectorSvg, SegmentedCartoonRasterizesBackToTheInput)
{
    sample::CartoonOptions o;
    o.paper_b = o.paper_a;  // flat paper: every region one colour, so the input is what the SVG can match
    const sample::CartoonArt art = sample::make_cartoon(o, sample::default_cartoon_shapes());
    const segment::Segmentation s = segment::segment(art.image, {}, ops::Exec::cpu());
    vector::VectorParams p;
    p.outline_colour = vector::outline_colour(s, art.image);
    EXPECT_LT(p.outline_colour[0], 0.3f);
    const vector::VectorImage v = vector::vectorize(s, p);
    const vector::Quality q = vector::measure_quality(v, art.image);
    EXPECT_EQ(q.gap_pixels, 0);
    // Mismatches sit along the outlines' anti-aliased edges (the segmentation's boundary, not the
    // drawing's, and the fit's 0.5 px tolerance).
    EXPECT_LT(q.raster_error, 0.06);
    EXPECT_EQ(xml_error(vector::to_svg(v)), "");
}

}  // namespace
}  // namespace celkit::test
