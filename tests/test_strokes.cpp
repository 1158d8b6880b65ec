// Strokes of mixed widths in one drawing (segment/regions.hpp, merge_stroke_cores; segment/extract.hpp):
// a stroke of any width from 2 to 16 px is one outline from edge to edge, not a thin ring around a dark
// "region" core; black fills wider than a stroke (a shoe, hair) stay regions; a fragment extracted by
// one click keeps the whole of the line around it. Ground truth: tools/segment_cartoon.hpp draws each
// shape's line at a known width and records which shape's line covers each pixel.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <vector>

#include "celkit/segment/extract.hpp"
#include "celkit/segment/select.hpp"
#include "segment_test_util.hpp"

namespace celkit::test {
namespace {

constexpr std::array<float, 3> black{0.06f, 0.05f, 0.05f};

struct Drawing {
    std::vector<sample::CartoonShape> shapes;
    std::vector<float> widths;  // per shape: its line width
};

// Six coloured fills with lines 2, 4, 8, 12, 16 and 3 px wide, a black shoe (52 x 30 px) and black
// hair (96 x 56 px) with thin lines, apart from each other on plain paper. 480 x 360 px.
Drawing mixed_widths()
{
    const std::array<float, 3> skin{0.95f, 0.72f, 0.48f}, red{0.85f, 0.20f, 0.20f}, blue{0.30f, 0.50f, 0.90f},
        yellow{0.95f, 0.85f, 0.20f}, green{0.35f, 0.75f, 0.35f}, violet{0.65f, 0.45f, 0.85f};
    Drawing d;
    d.shapes = {
        {false, 0.16f, 0.22f, 0.10f, 0.12f, skin, 2.0f},   {true, 0.50f, 0.22f, 0.12f, 0.10f, red, 4.0f},
        {false, 0.84f, 0.22f, 0.11f, 0.13f, blue, 8.0f},   {true, 0.17f, 0.62f, 0.11f, 0.12f, yellow, 12.0f},
        {false, 0.50f, 0.62f, 0.12f, 0.14f, green, 16.0f}, {false, 0.84f, 0.55f, 0.08f, 0.09f, violet, 3.0f},
        {true, 0.62f, 0.90f, 0.054f, 0.042f, black, 2.0f}, {false, 0.84f, 0.86f, 0.10f, 0.078f, black, 3.0f},
    };
    for (const auto& s : d.shapes) d.widths.push_back(s.outline_width);
    return d;
}

sample::CartoonArt draw(const Drawing& d)
{
    sample::CartoonOptions o;
    o.width = 480;
    o.height = 360;
    o.paper_a = o.paper_b = {0.97f, 0.96f, 0.93f};
    o.noise = 0.01f;
    return sample::make_cartoon(o, d.shapes);
}

TEST(Strokes, AStrokeOfAnyWidthIsOneOutline)
{
    const Drawing d = mixed_widths();
    const sample::CartoonArt art = draw(d);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    // The line pixels (its shape's line covers at least half of each) are outline, per width; the
    // lines of the black fills are part of the fills.
    for (std::size_t i = 0; i < d.shapes.size(); ++i) {
        if (d.shapes[i].colour == black) continue;
        long long line = 0, outline = 0;
        for (std::size_t p = 0; p < art.line.plane_size(); ++p)
            if (art.line.data()[p] == static_cast<int>(i) + 1) {
                ++line;
                outline += seg.labels.data()[p] == 0;
            }
        ASSERT_GT(line, 0) << "shape " << i;
        EXPECT_GE(double(outline) / double(line), 0.95) << "line of " << d.widths[i] << " px (shape " << i << ")";
        std::printf("line %4.1f px: %lld px, %.4f outline\n", d.widths[i], line, double(outline) / double(line));
    }
    // And no region lies inside the ink: each region, fills and black fills alike, is a true region.
    const std::vector<TruthRegion> truth = match_regions(art, seg.labels);
    std::vector<int> matched(seg.regions.size() + 1, 0);
    for (const TruthRegion& r : truth) {
        if (r.area < 100) continue;
        EXPECT_GE(r.iou, 0.9) << "shape " << r.shape << " (" << r.area << " px), the black shoe is 7, the hair 8";
        ++matched[r.segment];
    }
    for (std::size_t id = 1; id < matched.size(); ++id)
        EXPECT_EQ(matched[id], 1) << "segment " << id << " (" << seg.regions[id - 1].area << " px) is no true region";
    std::printf("mixed widths: sigma %.2f, %zu regions for %zu true ones, min IoU %.4f\n", seg.sigma,
                seg.regions.size(), truth.size(), min_iou(truth));
}

TEST(Strokes, OneClickKeepsTheWholeLineAround)
{
    const Drawing d = mixed_widths();
    const sample::CartoonArt art = draw(d);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    const int ss = seg.supersample;
    for (std::size_t i = 0; i < d.shapes.size(); ++i) {
        const sample::CartoonShape& s = d.shapes[i];
        segment::Selection click;
        click.points.push_back({s.cx * 480.0f, s.cy * 360.0f});
        const segment::Fragment f = segment::extract_fragment(seg, segment::select_regions(seg, click), ops::Exec::cpu());
        // The share of the shape's line in the fragment (a pixel counts when half its sub-pixels are in).
        long long line = 0, kept = 0;
        for (int y = 0; y < 360; ++y)
            for (int x = 0; x < 480; ++x) {
                if (art.line.at(x, y) != static_cast<int>(i) + 1) continue;
                ++line;
                int in = 0;
                for (int v = 0; v < ss; ++v)
                    for (int u = 0; u < ss; ++u) in += f.dense_mask.at(x * ss + u, y * ss + v);
                kept += 2 * in >= ss * ss;
            }
        EXPECT_GE(double(kept) / double(line), 0.95) << "line of " << d.widths[i] << " px (shape " << i << ")";
        std::printf("one click in shape %zu (line %4.1f px): %.4f of its line kept\n", i, d.widths[i],
                    double(kept) / double(line));
    }
}

// A face with a 12 px silhouette and four eyes inside it with 2 px lines, longer together than the
// silhouette: one thickness for the whole fragment (the median over its medial axis, the eyes' 2 px)
// kept only the inner half of the silhouette; the local thickness keeps all of it.
TEST(Strokes, OneClickKeepsAThickSilhouetteBesideThinInnerLines)
{
    const std::array<float, 3> skin{0.95f, 0.72f, 0.48f}, white{0.97f, 0.97f, 0.97f};
    const std::vector<sample::CartoonShape> shapes{
        {false, 0.50f, 0.50f, 0.36f, 0.40f, skin, 12.0f}, {false, 0.33f, 0.35f, 0.10f, 0.11f, white, 2.0f},
        {false, 0.67f, 0.35f, 0.10f, 0.11f, white, 2.0f}, {false, 0.33f, 0.65f, 0.10f, 0.11f, white, 2.0f},
        {false, 0.67f, 0.65f, 0.10f, 0.11f, white, 2.0f},
    };
    sample::CartoonOptions o;
    o.width = o.height = 300;
    o.paper_a = o.paper_b = {0.97f, 0.96f, 0.93f};
    o.noise = 0.01f;
    const sample::CartoonArt art = sample::make_cartoon(o, shapes);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    segment::Selection click;
    click.points.push_back({150.0f, 100.0f});
    const segment::Fragment f = segment::extract_fragment(seg, segment::select_regions(seg, click), ops::Exec::cpu());
    const int ss = seg.supersample;
    std::array<long long, 5> line{}, kept{};
    for (int y = 0; y < 300; ++y)
        for (int x = 0; x < 300; ++x) {
            const int id = art.line.at(x, y);
            if (id == 0) continue;
            int in = 0;
            for (int v = 0; v < ss; ++v)
                for (int u = 0; u < ss; ++u) in += f.dense_mask.at(x * ss + u, y * ss + v);
            ++line[id - 1];
            kept[id - 1] += 2 * in >= ss * ss;
        }
    for (int i = 0; i < 5; ++i) {
        EXPECT_GE(double(kept[i]) / double(line[i]), 0.95) << "line of shape " << i;
        std::printf("face and eyes: line of shape %d (%lld px) %.4f kept\n", i, line[i], double(kept[i]) / double(line[i]));
    }
    std::printf("median outline thickness %.2f px\n", f.outline_thickness);
}

}  // namespace
}  // namespace celkit::test
