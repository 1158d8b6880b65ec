// Cartoon segmentation (segment/*.hpp) on generated cartoons with known regions
// (tools/segment_cartoon.hpp): region accuracy, outline authentication against a dark background,
// one colour per painted colour, foreground/background classes, the sigma fit, and the building blocks
// (labelling, downsampling, homogeneity, mean shift) against brute-force expectations.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "celkit/core/image_io.hpp"
#include "celkit/segment/regions.hpp"
#include "celkit/segment/segment.hpp"
#include "segment_test_util.hpp"

namespace celkit::test {
namespace {

using segment::RegionClass;

struct Scored {
    sample::CartoonArt art;
    segment::Segmentation seg;
    std::vector<TruthRegion> truth;
};

Scored segment_cartoon(const sample::CartoonOptions& options, const segment::SegmentParams& params = {})
{
    Scored s{sample::make_cartoon(options, sample::default_cartoon_shapes()), {}, {}};
    s.seg = segment::segment(s.art.image, params, ops::Exec::cpu());
    s.truth = match_regions(s.art, s.seg.labels);
    return s;
}

// Segment id of the largest ground-truth region of a shape.
int segment_of_shape(const Scored& s, int shape)
{
    int best = 0, area = 0;
    for (const TruthRegion& r : s.truth)
        if (r.shape == shape && r.area > area) {
            area = r.area;
            best = r.segment;
        }
    return best;
}

TEST(Segment, RegionsMatchTheGroundTruth)
{
    for (unsigned seed : {1u, 2u}) {
        sample::CartoonOptions o;
        o.seed = seed;
        const Scored s = segment_cartoon(o);
        int counted = 0;
        for (const TruthRegion& r : s.truth) {
            if (r.area < 100) continue;
            ++counted;
            EXPECT_GE(r.iou, 0.9) << "seed " << seed << ": shape " << r.shape << " (" << r.area << " px)";
        }
        EXPECT_EQ(counted, 9) << "seed " << seed;  // paper, 9 shapes but one pupil (97 px)
        EXPECT_EQ(s.truth.size(), 10u);
        std::printf("seed %u: sigma %.2f, %zu segments, min IoU %.4f over %d regions\n", seed, s.seg.sigma,
                    s.seg.regions.size(), min_iou(s.truth), counted);
    }
}

// A dark textured background touching the outlines (luminance ~0.2 vs ink 0.05): the outlines are
// kept (no peeling) and the background and the shapes keep their regions (no leaking).
TEST(Segment, AuthenticationKeepsOutlinesOnADarkBackground)
{
    sample::CartoonOptions o;
    o.paper_a = {0.26f, 0.22f, 0.30f};
    o.paper_b = {0.18f, 0.15f, 0.22f};
    const Scored s = segment_cartoon(o);
    EXPECT_GE(min_iou(s.truth), 0.9);
    // Ink cores (pixels fully inside a stroke of width >= 2) must be outline.
    const sample::CartoonArt& art = s.art;
    std::size_t cores = 0, kept = 0;
    for (int y = 1; y + 1 < o.height; ++y)
        for (int x = 1; x + 1 < o.width; ++x) {
            bool core = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) core &= art.outline.at(x + dx, y + dy) == 1;
            if (!core) continue;
            ++cores;
            kept += s.seg.labels.at(x, y) == 0;
        }
    ASSERT_GT(cores, 500u);
    EXPECT_GE(double(kept) / double(cores), 0.97);
    segment::SegmentParams plain;
    plain.outline.authenticate = false;
    const Scored d = segment_cartoon(o, plain);
    std::printf("dark background: min IoU %.4f authenticated, %.4f detection only; ink cores kept %.4f\n",
                min_iou(s.truth), min_iou(d.truth), double(kept) / double(cores));
}

TEST(Segment, EqualColoursGetOneClusterColour)
{
    const Scored s = segment_cartoon({});
    auto colour = [&](int shape) {
        const int id = segment_of_shape(s, shape);
        EXPECT_GT(id, 0) << "shape " << shape;
        return id > 0 ? s.seg.regions[id - 1].colour : std::array<float, 3>{-1, -1, -1};
    };
    EXPECT_EQ(colour(2), colour(3));  // the eyes
    EXPECT_EQ(colour(4), colour(5));  // the pupils
    EXPECT_EQ(colour(6), colour(7));  // shirt and ball
    EXPECT_NE(colour(1), colour(6));
    EXPECT_NE(colour(2), colour(8));
    // The cluster colour is the painted one (within noise): shirt red (0.85, 0.2, 0.2).
    EXPECT_NEAR(colour(6)[0], 0.85f, 0.03f);
    EXPECT_NEAR(colour(6)[1], 0.20f, 0.03f);
}

TEST(Segment, BackgroundRegionsAreBackground)
{
    const Scored s = segment_cartoon({});
    for (int shape = 0; shape <= 9; ++shape) {
        const int id = segment_of_shape(s, shape);
        ASSERT_GT(id, 0) << "shape " << shape;
        // Shape 0 is the paper (large), 9 the small hole showing it (textured); the rest are flat.
        const RegionClass expected = shape == 0 || shape == 9 ? RegionClass::background : RegionClass::foreground;
        EXPECT_EQ(s.seg.regions[id - 1].region_class, expected) << "shape " << shape;
    }
    EXPECT_TRUE(s.seg.regions[segment_of_shape(s, 9) - 1].textured);
    // A per-region override wins.
    segment::SegmentParams params;
    params.classify.overrides[segment_of_shape(s, 9)] = RegionClass::foreground;
    params.classify.overrides[segment_of_shape(s, 1)] = RegionClass::background;
    const segment::Segmentation o = segment::segment(s.art.image, params, ops::Exec::cpu());
    EXPECT_EQ(o.regions[segment_of_shape(s, 9) - 1].region_class, RegionClass::foreground);
    EXPECT_EQ(o.regions[segment_of_shape(s, 1) - 1].region_class, RegionClass::background);
}

// The area rule counts only what touches the border: a body enclosed by its outline that fills 45% of
// the frame is foreground (a seal's body); a flat wall as large that touches the border is background.
TEST(Segment, ALargeEnclosedRegionIsForegroundALargeBorderOneBackground)
{
    const std::array<float, 3> grey{0.55f, 0.60f, 0.68f}, blue{0.30f, 0.50f, 0.90f};
    sample::CartoonOptions o;
    o.paper_a = o.paper_b = {0.97f, 0.96f, 0.93f};
    // A box running off the left edge (30% of the frame), and a body inside the frame (45%).
    const std::vector<sample::CartoonShape> shapes{
        {true, 0.10f, 0.50f, 0.25f, 0.60f, grey, 3.0f},
        {false, 0.64f, 0.50f, 0.34f, 0.42f, blue, 3.0f},
    };
    const sample::CartoonArt art = sample::make_cartoon(o, shapes);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    const std::vector<TruthRegion> truth = match_regions(art, seg.labels);
    int checked = 0;
    for (const TruthRegion& r : truth) {
        if (r.shape == 0 || r.area < 1000) continue;
        ASSERT_GT(r.segment, 0) << "shape " << r.shape;
        const segment::Region& region = seg.regions[r.segment - 1];
        EXPECT_GT(region.area, 0.25 * 320 * 240) << "shape " << r.shape << " should be over the area limit";
        EXPECT_EQ(region.region_class, r.shape == 1 ? RegionClass::background : RegionClass::foreground)
            << "shape " << r.shape;
        ++checked;
    }
    EXPECT_EQ(checked, 2);
}

// The texture rule with the border: a textured region on the border is background, and so is one of its
// colour cluster enclosed by the drawing (the scenery through a hole); an enclosed textured region of
// another cluster (hair with highlights, an iris with its glint) is part of the drawing. Without the
// border or the clusters every textured region is background, as before.
TEST(Segment, EnclosedTexturedRegionsAreBackgroundOnlyOfTheBordersClusters)
{
    std::vector<segment::RegionStats> stats(5);
    for (auto& r : stats) r.area = 100, r.textured = true;
    stats[4].textured = false;
    const std::vector<bool> paper(5, false), border{true, false, false, true, false};
    const std::vector<int> cluster{0, 0, 1, 2, 1};
    const std::vector<RegionClass> c = segment::classify_regions(stats, 100000, {}, paper, border, cluster);
    EXPECT_EQ(c[0], RegionClass::background);  // textured scenery on the border
    EXPECT_EQ(c[1], RegionClass::background);  // the same seen through a hole
    EXPECT_EQ(c[2], RegionClass::foreground);  // textured, enclosed, a colour the border does not show
    EXPECT_EQ(c[3], RegionClass::background);
    EXPECT_EQ(c[4], RegionClass::foreground);  // flat
    EXPECT_EQ(segment::classify_regions(stats, 100000, {}, paper, border)[2], RegionClass::background);  // no clusters
    const std::vector<RegionClass> legacy = segment::classify_regions(stats, 100000, {}, paper, {}, {});
    for (int i = 0; i < 4; ++i) EXPECT_EQ(legacy[static_cast<std::size_t>(i)], RegionClass::background) << i;
}

// Vertical dark lines of one width on white: sigma = width / 2 (nearest candidate).
TEST(Segment, PaperSplitByTheDrawingIsBackground)
{
    // White paper cut into four parts (12-14 % of the frame each, under the area limit) by three boxes
    // running off the top and bottom (16 % each); a white eye inside the middle box has the paper's
    // colour but does not touch the border.
    sample::CartoonOptions o;
    o.paper_a = o.paper_b = {0.98f, 0.98f, 0.98f};
    const std::array<float, 3> blue{0.3f, 0.5f, 0.9f};
    const std::vector<sample::CartoonShape> shapes{
        {true, 0.2f, 0.5f, 0.08f, 0.6f, blue, 3.0f},
        {true, 0.5f, 0.5f, 0.08f, 0.6f, blue, 3.0f},
        {true, 0.8f, 0.5f, 0.08f, 0.6f, blue, 3.0f},
        {false, 0.5f, 0.5f, 0.05f, 0.07f, {0.98f, 0.98f, 0.98f}, 2.0f},
    };
    const sample::CartoonArt art = sample::make_cartoon(o, shapes);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    auto class_at = [&](int x, int y) {
        const int id = seg.labels.at(x, y);
        EXPECT_GT(id, 0) << x << "," << y;
        return id > 0 ? seg.regions[id - 1].region_class : RegionClass::foreground;
    };
    EXPECT_NE(seg.labels.at(10, 120), seg.labels.at(300, 120));  // separate paper regions
    for (const int x : {10, 110, 210, 305}) EXPECT_EQ(class_at(x, 120), RegionClass::background) << x;
    EXPECT_EQ(class_at(160, 120), RegionClass::foreground);  // the eye
    EXPECT_EQ(class_at(160, 40), RegionClass::foreground);   // the box
    segment::SegmentParams area_only;
    area_only.classify.paper_from_border = false;
    const segment::Segmentation a = segment::segment(art.image, area_only, ops::Exec::cpu());
    EXPECT_EQ(a.regions[a.labels.at(10, 120) - 1].region_class, RegionClass::foreground);
}

TEST(Segment, SigmaFitsTheOutlineThickness)
{
    for (float width : {1.5f, 2.0f, 4.0f, 8.0f}) {
        ImageF img(160, 64, 1, 1.0f);
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 160; ++x)
                for (float cx : {30.3f, 70.6f, 110.1f, 140.5f}) {
                    const float cover = std::clamp(width / 2 + 0.5f - std::abs(x + 0.5f - cx), 0.0f, 1.0f);
                    img.at(x, y) = std::min(img.at(x, y), 1.0f - 0.9f * cover);
                }
        const float sigma = segment::fit_sigma(img, {}, ops::Exec::cpu());
        EXPECT_GE(sigma, width / 2 / 1.45f) << width;
        EXPECT_LE(sigma, width / 2 * 1.45f) << width;
    }
    EXPECT_EQ(segment::fit_sigma(ImageF(32, 32, 1, 1.0f), {}, ops::Exec::cpu()), segment::SigmaFitParams{}.fallback);
}

// A fill as dark as the ink (black hair) and a dark brown one, each bounded by an outline, beside light
// fills: the LoG-negative band along their edges is outline, their interiors stay regions (neither
// swallowed as outline nor merged through a rejected band), and the band goes back to them.
TEST(Segment, DarkFillsBoundedByOutlinesStayRegions)
{
    const std::array<float, 3> skin{0.95f, 0.72f, 0.48f}, black{0.06f, 0.05f, 0.05f}, brown{0.30f, 0.15f, 0.03f},
        white{0.97f, 0.97f, 0.97f}, yellow{0.95f, 0.85f, 0.20f};
    const std::vector<sample::CartoonShape> shapes{
        {false, 0.30f, 0.55f, 0.20f, 0.30f, skin, 3.0f},  {true, 0.30f, 0.22f, 0.17f, 0.08f, black, 3.0f},
        {true, 0.30f, 0.08f, 0.12f, 0.05f, yellow, 2.0f}, {false, 0.72f, 0.50f, 0.20f, 0.30f, brown, 3.0f},
        {false, 0.70f, 0.42f, 0.06f, 0.08f, white, 2.5f}, {false, 0.72f, 0.75f, 0.12f, 0.08f, yellow, 3.0f},
        {false, 0.30f, 0.60f, 0.05f, 0.07f, black, 2.0f},
    };
    const sample::CartoonArt art = sample::make_cartoon({}, shapes);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    const std::vector<TruthRegion> truth = match_regions(art, seg.labels);
    std::vector<int> seen(seg.regions.size() + 1, 0);
    for (const TruthRegion& r : truth) {
        if (r.area < 100) continue;
        EXPECT_GE(r.iou, 0.9) << "shape " << r.shape << " (" << r.area << " px)";
        ++seen[r.segment];
    }
    for (std::size_t id = 1; id < seen.size(); ++id) EXPECT_LE(seen[id], 1) << "segment " << id << " merges regions";
    std::printf("dark fills: sigma %.2f, %zu segments, min IoU %.4f\n", seg.sigma, seg.regions.size(), min_iou(truth));
}

// Thin inner outlines (2 px) and thick silhouettes (8 px), with black and dark brown fills whose
// edges are step edges, not lines: sigma fits the thin outlines (w / 2), which close the small regions;
// the thick ones stay outline at that sigma. (The median of all ridge votes gave 4.)
TEST(Segment, SigmaFitsTheThinOutlinesBesideThickOnes)
{
    std::vector<sample::CartoonShape> shapes = sample::default_cartoon_shapes();
    for (sample::CartoonShape& s : shapes) s.outline_width = 2.0f;
    for (int i : {0, 5, 7}) shapes[i].outline_width = 8.0f;  // body, shirt, box
    shapes[1].colour = {0.06f, 0.05f, 0.05f};                // an eye in ink colour, the ball dark brown
    shapes[6].colour = {0.30f, 0.15f, 0.03f};
    const sample::CartoonArt art = sample::make_cartoon({}, shapes);
    const float sigma = segment::fit_sigma(io::to_luminance(art.image), {}, ops::Exec::cpu());
    EXPECT_GE(sigma, 1.0f / 1.45f);
    EXPECT_LE(sigma, 1.0f * 1.45f);
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    const std::vector<TruthRegion> truth = match_regions(art, seg.labels);
    EXPECT_GE(min_iou(truth), 0.9);
    std::printf("outlines 2 and 8 px: sigma %.2f, min IoU %.4f\n", sigma, min_iou(truth));
}

TEST(Segment, LabellingIsFourConnectedAndDropsSlivers)
{
    // Outline: a diagonal staircase (8-connected only) splits the plane for 4-connected regions.
    ImageU8 outline(8, 8, 1);
    for (int i = 0; i < 8; ++i) outline.at(i, 7 - i) = 1;
    outline.at(7, 7) = 1;
    outline.at(6, 6) = 1;
    outline.at(7, 6) = 1;  // (7,7) is a 1-pixel region enclosed: becomes outline below
    const segment::DenseRegions r = segment::label_regions(outline, 2);
    EXPECT_EQ(r.count, 2);
    EXPECT_EQ(r.labels.at(0, 0), 1);
    EXPECT_EQ(r.labels.at(7, 5), 2);
    EXPECT_EQ(r.labels.at(5, 5), 2);
    // Majority of each 2x2 block, outline included; ids renumbered in raster order.
    segment::DenseRegions d{ImageI32(4, 2, 1), 3};
    const std::int32_t v[8] = {3, 3, 0, 1, 3, 0, 1, 1};
    for (int i = 0; i < 8; ++i) d.labels.data()[i] = v[i];
    const segment::Regions down = segment::downsample_regions(d, 2);
    EXPECT_EQ(down.count, 2);
    EXPECT_EQ(down.labels.at(0, 0), 1);  // 3, 3, 3, 0 -> region 3, renumbered 1
    EXPECT_EQ(down.labels.at(1, 0), 2);  // 0, 1, 1, 1 -> region 1, renumbered 2
}

TEST(Segment, HomogeneityAndMeanShift)
{
    // Region 1: one colour with noise; region 2: two tones in stripes.
    ImageI32 labels(64, 32, 1);
    ImageF lab(64, 32, 3);
    std::mt19937 rng(3);
    std::normal_distribution<float> noise(0.0f, 1.5f);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) {
            labels.at(x, y) = x < 32 ? 1 : 2;
            const float l = x < 32 ? 60.0f : ((x / 3) % 2 ? 70.0f : 50.0f);
            lab.at(x, y, 0) = l + noise(rng);
            lab.at(x, y, 1) = 10.0f + noise(rng);
            lab.at(x, y, 2) = -5.0f + noise(rng);
        }
    const auto stats = segment::region_stats(labels, 2, lab, {});
    EXPECT_FALSE(stats[0].textured);
    EXPECT_TRUE(stats[1].textured);
    EXPECT_NEAR(stats[0].median[0], 60.0f, 1.0f);
    // Mean shift: two groups 3 delta E wide, 30 apart, give two modes; members share them exactly.
    const std::vector<segment::Lab> points{{50, 0, 0}, {52, 1, 0}, {51, -1, 1}, {80, 0, 0}, {82, 1, 1}};
    const std::vector<float> weights{1, 2, 1, 3, 1};
    const segment::Clusters c = segment::mean_shift(points, weights, {});
    ASSERT_EQ(c.modes.size(), 2u);
    EXPECT_EQ(c.of_point[0], c.of_point[1]);
    EXPECT_EQ(c.of_point[1], c.of_point[2]);
    EXPECT_EQ(c.of_point[3], c.of_point[4]);
    EXPECT_NE(c.of_point[0], c.of_point[3]);
    EXPECT_NEAR(c.modes[c.of_point[0]][0], (50 + 2 * 52 + 51) / 4.0f, 1e-3f);
}

TEST(Segment, LabColourRoundTrip)
{
    for (const std::array<float, 3> rgb :
         {std::array<float, 3>{1, 1, 1}, {0, 0, 0}, {0.85f, 0.2f, 0.2f}, {0.3f, 0.5f, 0.9f}}) {
        const segment::Lab lab = segment::srgb_to_lab(rgb);
        const auto back = segment::lab_to_srgb(lab);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], rgb[c], 1e-4f);
    }
    EXPECT_NEAR(segment::srgb_to_lab({1, 1, 1})[0], 100.0f, 1e-3f);
    const segment::Lab red = segment::srgb_to_lab({1, 0, 0});  // published: 53.24, 80.09, 67.20
    EXPECT_NEAR(red[0], 53.24f, 0.05f);
    EXPECT_NEAR(red[1], 80.09f, 0.1f);
    EXPECT_NEAR(red[2], 67.20f, 0.1f);
}

// 4000x4000: a serpentine of outlines makes one region 16M pixels long in fill order, the case that
// overflows a recursive fill. Every queue walk of the pipeline runs on it (detection, authentication,
// labelling, trimming, the input-resolution map) at supersample 1; the per-pixel passes between them
// (LoG, Lab conversion: plain loops, no fill) are replaced by the mask of the anti-aliased ink (the
// LoG-negative area of a stroke reaches its half-covered edge pixels), which keeps
// the test to about a second. The whole pipeline at this size ran 6-19 s.
TEST(Segment, HugeImageDoesNotOverflowTheStack)
{
    const int n = 4000;
    ImageF img(n, n, 1, 0.9f);
    std::size_t strokes = 0;
    for (int y = 8; y < n - 8; y += 16, ++strokes)
        for (int x = 0; x < n; ++x) {
            const bool gap = (y / 16) % 2 ? x < 40 : x >= n - 40;
            if (!gap)
                for (int t = -1; t < 4; ++t) img.at(x, y + t) = t == -1 || t == 3 ? 0.5f : 0.05f;  // anti-aliased
        }
    const auto t0 = std::chrono::steady_clock::now();
    segment::OutlineInputs inputs{img, img, ImageU8(n, n, 1)};
    for (std::size_t p = 0; p < img.plane_size(); ++p) inputs.negative.data()[p] = img.data()[p] < 0.7f ? 1 : 0;
    segment::Outlines outlines = segment::detect_outlines(inputs, {});
    EXPECT_EQ(outlines.seeds.size(), strokes);
    segment::authenticate_outlines(inputs, outlines);
    segment::DenseRegions dense = segment::label_regions(outlines.mask, 1);
    ASSERT_EQ(dense.count, 1);
    segment::trim_outlines(dense, inputs.intensity, 0.05f, 4);
    const segment::Regions r = segment::downsample_regions(std::move(dense), 1);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.count, 1);
    long long area = 0;
    for (std::int32_t l : r.labels.data()) area += l == 1;
    EXPECT_GT(area, static_cast<long long>(n) * n * 3 / 4);
    EXPECT_EQ(r.labels.at(n / 2, 4), 1);
    EXPECT_EQ(r.labels.at(n / 2, n - 4), 1);
    std::printf("4000x4000 fills (supersample 1): %.0f ms\n", ms);
}

}  // namespace
}  // namespace celkit::test
