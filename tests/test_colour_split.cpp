// Colour boundaries without lines (segment/colour_split.hpp): areas painted edge to edge without an
// outline between them (a bow on a face, a body on the page with no contour) become separate regions,
// while a smooth gradient stays one region and a two-tone texture of small blobs stays whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "celkit/segment/segment.hpp"
#include "segment_test_util.hpp"

namespace celkit::test {
namespace {

sample::CartoonOptions plain_paper()
{
    sample::CartoonOptions o;
    o.paper_a = o.paper_b = {0.97f, 0.96f, 0.93f};
    return o;
}

// A face with an outline, a bow, a cheek and an eye's white painted on it without lines, and an
// outline-less yellow body standing on the page: every area is its own region, matched at IoU >= 0.9
// (the eye's white, about 290 px, at 0.75: its boundary is a fifth of its pixels). The eye is smaller
// than the parts' minimum area once the edge band has taken its rim; counting the band nearest to it,
// it is a part.
TEST(ColourSplit, AreasWithoutALineBetweenThemAreSeparateRegions)
{
    const std::array<float, 3> skin{0.95f, 0.72f, 0.48f}, blue{0.30f, 0.50f, 0.90f}, pink{0.95f, 0.55f, 0.60f},
        yellow{0.95f, 0.85f, 0.20f}, white{0.98f, 0.98f, 0.97f};
    const std::vector<sample::CartoonShape> shapes{
        {false, 0.32f, 0.50f, 0.24f, 0.36f, skin, 3.0f},  {true, 0.32f, 0.80f, 0.12f, 0.06f, blue, 0.0f},
        {false, 0.24f, 0.45f, 0.06f, 0.07f, pink, 0.0f},  {false, 0.76f, 0.55f, 0.16f, 0.30f, yellow, 0.0f},
        {false, 0.42f, 0.33f, 0.03f, 0.04f, white, 0.0f},
    };
    const sample::CartoonArt art = sample::make_cartoon(plain_paper(), shapes);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    const std::vector<TruthRegion> truth = match_regions(art, seg.labels);
    std::vector<int> matched(seg.regions.size() + 1, 0);
    for (const TruthRegion& r : truth) {
        if (r.area < 100) continue;
        EXPECT_GE(r.iou, r.shape == 5 ? 0.75 : 0.9) << "shape " << r.shape << " (" << r.area << " px)";
        ++matched[r.segment];
    }
    for (std::size_t id = 1; id < matched.size(); ++id) EXPECT_LE(matched[id], 1) << "segment " << id << " merges";
    // The body on the page is foreground: the page is background, the body is not paper-coloured.
    int body = 0;
    for (const TruthRegion& r : truth)
        if (r.shape == 4) body = r.segment;
    ASSERT_GT(body, 0);
    EXPECT_EQ(seg.regions[body - 1].region_class, segment::RegionClass::foreground);
    std::printf("colour-only boundaries: %zu regions, min IoU %.4f\n", seg.regions.size(), min_iou(truth));

    // Without the split, they merge (the case this guards).
    segment::SegmentParams off;
    off.colour_split.enabled = false;
    const segment::Segmentation merged = segment::segment(art.image, off, ops::Exec::cpu());
    EXPECT_LT(min_iou(match_regions(art, merged.labels)), 0.9);
}

// An outlined shape filled with a smooth horizontal gradient across 90 delta E: one region, however far
// apart its two ends are in colour.
TEST(ColourSplit, ASmoothGradientStaysOneRegion)
{
    const std::vector<sample::CartoonShape> shapes{{false, 0.5f, 0.5f, 0.40f, 0.40f, {0.5f, 0.5f, 0.5f}, 3.0f}};
    sample::CartoonArt art = sample::make_cartoon(plain_paper(), shapes);
    const int w = art.image.width(), h = art.image.height();
    const std::array<float, 3> left{0.95f, 0.55f, 0.25f}, right{0.25f, 0.55f, 0.95f};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (art.shape.at(x, y) != 1 || art.outline.at(x, y)) continue;
            const float t = std::clamp((x - 0.1f * w) / (0.8f * w), 0.0f, 1.0f);
            for (int k = 0; k < 3; ++k) art.image.at(x, y, k) = left[k] * (1 - t) + right[k] * t;
        }
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    const std::vector<TruthRegion> truth = match_regions(art, seg.labels);
    for (const TruthRegion& r : truth)
        if (r.shape == 1) {
            EXPECT_GE(r.iou, 0.95) << "the gradient split";
            std::printf("gradient: %zu regions, IoU %.4f\n", seg.regions.size(), r.iou);
        }
}

// The textured paper of the default cartoon (two tones in blobs of about 10 px) keeps its regions whole:
// the blobs are smaller than a part.
TEST(ColourSplit, SmallBlobsOfATextureDoNotSplitIt)
{
    const sample::CartoonArt art = sample::make_cartoon({}, sample::default_cartoon_shapes());
    segment::SegmentParams off;
    off.colour_split.enabled = false;
    const segment::Segmentation with = segment::segment(art.image, {}, ops::Exec::cpu());
    const segment::Segmentation without = segment::segment(art.image, off, ops::Exec::cpu());
    EXPECT_EQ(with.regions.size(), without.regions.size());
    EXPECT_GE(min_iou(match_regions(art, with.labels)), 0.9);
}

}  // namespace
}  // namespace celkit::test
