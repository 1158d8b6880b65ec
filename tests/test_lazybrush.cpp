// LazyBrush painting on synthetic drawings with known regions (anti-aliased strokes drawn here):
// every scribbled region is recovered (IoU >= 0.98, stroke pixels excluded), also through 1-3 px gaps
// when each side has a scribble; soft scribbles crossing a line are cut off there, hard ones win;
// regions no scribble reaches get the background label.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "celkit/paint/flat.hpp"
#include "celkit/paint/lazybrush.hpp"

namespace celkit::test {
namespace {

using paint::LazyBrushParams;

struct Drawing {
    ImageF intensity;
    ImageU8 stroke;  // pixels where the ink covers more than 10%
};

// White paper with anti-aliased ink: `ink(x, y)` is the distance to the stroke's centre line minus
// its half width (negative inside), coverage falls off over one pixel.
Drawing draw(int w, int h, const std::function<float(float, float)>& ink)
{
    Drawing d{ImageF(w, h, 1, 1.0f), ImageU8(w, h, 1, 0)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float cover = std::clamp(0.5f - ink(x + 0.5f, y + 0.5f), 0.0f, 1.0f);
            d.intensity.at(x, y) = 1.0f - 0.9f * cover;
            d.stroke.at(x, y) = cover > 0.1f ? 1 : 0;
        }
    return d;
}

float ring(float x, float y, float cx, float cy, float r, float half_width)
{
    return std::abs(std::hypot(x - cx, y - cy) - r) - half_width;
}

Scribble scribble(int label, std::vector<ScenePoint> points, float width = 3.0f, bool hard = false)
{
    return {label, std::move(points), width, hard};
}

// IoU of {labels == label} and {region}, both without stroke pixels.
double iou(const ImageI32& labels, int label, const ImageU8& stroke, const std::function<bool(int, int)>& region)
{
    std::size_t both = 0, either = 0;
    for (int y = 0; y < labels.height(); ++y)
        for (int x = 0; x < labels.width(); ++x) {
            if (stroke.at(x, y)) continue;
            const bool a = labels.at(x, y) == label, b = region(x, y);
            both += a && b;
            either += a || b;
        }
    return either ? double(both) / double(either) : 1.0;
}

const ops::Exec kCpu = ops::Exec::cpu();

TEST(LazyBrush, RecoversRegionsOfThinAndThickStrokes)
{
    const int w = 160, h = 120;
    // A thin ring (1 px) and a thick ring (5 px) side by side.
    const Drawing d = draw(w, h, [](float x, float y) {
        return std::min(ring(x, y, 45, 60, 30, 0.5f), ring(x, y, 115, 60, 30, 2.5f));
    });
    const std::vector<Scribble> s{scribble(1, {{40, 55}, {50, 65}}), scribble(2, {{110, 60}, {120, 62}}),
                                  scribble(3, {{5, 5}, {150, 8}})};
    const ImageI32 labels = paint::lazybrush(d.intensity, s, 4, {}, kCpu);
    EXPECT_GE(iou(labels, 1, d.stroke, [](int x, int y) { return std::hypot(x + 0.5 - 45, y + 0.5 - 60) < 30; }), 0.98);
    EXPECT_GE(iou(labels, 2, d.stroke, [](int x, int y) { return std::hypot(x + 0.5 - 115, y + 0.5 - 60) < 30; }), 0.98);
    EXPECT_GE(iou(labels, 3, d.stroke, [](int x, int y) {
                  return std::hypot(x + 0.5 - 45, y + 0.5 - 60) >= 30 && std::hypot(x + 0.5 - 115, y + 0.5 - 60) >= 30;
              }),
              0.98);
}

// The README's statement: gaps up to 12 px hold with a scribble of 10 px on each side (measured
// limits: 13 px with 10-px scribbles, 17 px with 20-px ones, the contraction's bound 2 * 8 + 1).
TEST(LazyBrush, GapsUpTo12PxDoNotLeak)
{
    for (int gap : {4, 8, 12}) {
        SCOPED_TRACE("gap " + std::to_string(gap));
        const int w = 160, h = 130;
        const Drawing d = draw(w, h, [gap](float x, float y) {
            const float r = ring(x, y, 80, 65, 50, 1.0f);
            return (x > 120 && std::abs(y - 65) < gap * 0.5f) ? 10.0f : r;
        });
        const std::vector<Scribble> s{scribble(1, {{75, 65}, {85, 65}}), scribble(2, {{5, 5}, {15, 5}})};
        const ImageI32 labels = paint::lazybrush(d.intensity, s, 3, {}, kCpu);
        EXPECT_GE(iou(labels, 1, d.stroke, [](int x, int y) { return std::hypot(x + 0.5 - 80, y + 0.5 - 65) < 50; }), 0.98);
    }
}

TEST(LazyBrush, GapsDoNotLeakWhenBothSidesHaveScribbles)
{
    for (int gap : {1, 2, 3}) {
        SCOPED_TRACE("gap " + std::to_string(gap));
        const int w = 120, h = 100;
        // A 2-px ring with a gap of `gap` px at its right.
        const Drawing d = draw(w, h, [gap](float x, float y) {
            const float r = ring(x, y, 60, 50, 35, 1.0f);
            return (x > 90 && std::abs(y - 50) < gap * 0.5f) ? 10.0f : r;
        });
        const std::vector<Scribble> s{scribble(1, {{50, 50}, {70, 50}}), scribble(2, {{5, 5}, {110, 5}})};
        const ImageI32 labels = paint::lazybrush(d.intensity, s, 3, {}, kCpu);
        EXPECT_GE(iou(labels, 1, d.stroke, [](int x, int y) { return std::hypot(x + 0.5 - 60, y + 0.5 - 50) < 35; }), 0.98);
    }
}

TEST(LazyBrush, SoftScribblesStopAtLinesAndHardOnesWin)
{
    const int w = 120, h = 100;
    const Drawing d = draw(w, h, [](float x, float y) { return ring(x, y, 60, 50, 30, 1.0f); });
    // Label 1's scribble starts inside and overshoots the ring by ~8 px.
    const std::vector<Scribble> soft{scribble(1, {{60, 50}, {98, 50}}), scribble(2, {{5, 5}, {110, 5}})};
    const ImageI32 a = paint::lazybrush(d.intensity, soft, 3, {}, kCpu);
    EXPECT_EQ(a.at(96, 50), 2);  // the overshoot outside the ring is not painted 1
    EXPECT_GE(iou(a, 1, d.stroke, [](int x, int y) { return std::hypot(x + 0.5 - 60, y + 0.5 - 50) < 30; }), 0.98);
    std::vector<Scribble> hard = soft;
    hard[0].hard = true;
    const ImageI32 b = paint::lazybrush(d.intensity, hard, 3, {}, kCpu);
    EXPECT_EQ(b.at(96, 50), 1);  // hard scribble pixels keep their label
}

TEST(LazyBrush, UnreachedRegionsGetTheBackgroundLabel)
{
    const int w = 140, h = 80;
    const Drawing d = draw(w, h, [](float x, float y) {
        return std::min(ring(x, y, 35, 40, 25, 1.0f), ring(x, y, 105, 40, 25, 1.0f));
    });
    // Scribbles in the left ring and outside; none in the right ring.
    const std::vector<Scribble> s{scribble(1, {{35, 40}}, 5.0f), scribble(2, {{70, 3}, {75, 3}})};
    LazyBrushParams params;
    params.background_label = 0;
    const ImageI32 labels = paint::lazybrush(d.intensity, s, 3, params, kCpu);
    EXPECT_GE(iou(labels, 0, d.stroke, [](int x, int y) { return std::hypot(x + 0.5 - 105, y + 0.5 - 40) < 25; }), 0.98);
    EXPECT_GE(iou(labels, 1, d.stroke, [](int x, int y) { return std::hypot(x + 0.5 - 35, y + 0.5 - 40) < 25; }), 0.98);
    EXPECT_EQ(labels.at(70, 70), 2);
}

TEST(LazyBrush, OneLabelFillsWhatItReaches)
{
    const int w = 60, h = 40;
    const Drawing d = draw(w, h, [](float x, float y) { return ring(x, y, 30, 20, 12, 1.0f); });
    const ImageI32 labels = paint::lazybrush(d.intensity, {scribble(1, {{2, 2}})}, 2, {}, kCpu);
    EXPECT_EQ(labels.at(58, 38), 1);
    EXPECT_EQ(labels.at(30, 20), 0);  // inside the ring: not reached, background
}

// Pixels where two label images differ.
std::size_t differing(const ImageI32& a, const ImageI32& b)
{
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.data().size(); ++i) n += a.data()[i] != b.data()[i];
    return n;
}

// Contracting deep paper changes no label on drawings whose gaps are narrow.
TEST(LazyBrush, ContractionMatchesTheFullGrid)
{
    const int w = 173, h = 131;
    const Drawing d = draw(w, h, [](float x, float y) {
        const float a = std::min(ring(x, y, 50, 60, 35, 1.0f), ring(x, y, 120, 60, 40, 2.0f));
        const float b = std::min(ring(x, y, 120, 60, 15, 0.7f), std::abs(y - 60) - 0.8f);  // a bar through both
        return (x > 80 && x < 83) ? std::min(a, ring(x, y, 120, 60, 15, 0.7f)) : std::min(a, b);
    });
    const std::vector<Scribble> s{scribble(1, {{40, 40}, {55, 45}}), scribble(2, {{45, 75}, {60, 80}}),
                                  scribble(3, {{120, 30}, {135, 35}}), scribble(4, {{120, 60}}, 5.0f),
                                  scribble(2, {{110, 85}, {125, 90}}), scribble(0, {{3, 3}, {160, 3}})};
    LazyBrushParams exact;
    exact.contract_distance = 0.0f;
    const ImageI32 a = paint::lazybrush(d.intensity, s, 5, {}, kCpu);
    const ImageI32 b = paint::lazybrush(d.intensity, s, 5, exact, kCpu);
    EXPECT_EQ(differing(a, b), 0u);
}

// A repaint after an edit equals painting the edited scribbles from scratch, here where the regions
// are closed, and it only cuts the touched regions.
TEST(LazyBrush, RepaintMatchesAFullPainting)
{
    const int w = 161, h = 97;
    const Drawing d = draw(w, h, [](float x, float y) {
        return std::min({ring(x, y, 40, 48, 30, 1.0f), ring(x, y, 115, 48, 35, 1.0f), std::abs(x - 115) - 0.8f +
                         (std::hypot(x - 115, y - 48) > 35 ? 100.0f : 0.0f)});
    });
    std::vector<Scribble> s{scribble(1, {{35, 45}, {45, 50}}), scribble(2, {{100, 40}, {105, 55}}),
                            scribble(2, {{125, 40}, {130, 55}}), scribble(0, {{3, 3}, {150, 3}})};
    paint::LazyBrush brush(d.intensity, 4, {}, kCpu);
    (void)brush.paint(s);
    auto expect_full = [&](const char* what) {
        SCOPED_TRACE(what);
        EXPECT_EQ(differing(brush.labels(), paint::lazybrush(d.intensity, s, 4, {}, kCpu)), 0u);
    };
    s[0].points[1] = {48, 40};  // moved inside its ring: nothing to cut
    (void)brush.repaint(s);
    expect_full("move");
    EXPECT_EQ(brush.last_cuts(), 0);
    s[2].label = 3;  // the right half of the right ring becomes label 3: one cut of that ring
    (void)brush.repaint(s);
    expect_full("relabel");
    EXPECT_EQ(brush.last_cuts(), 1);
    EXPECT_LT(brush.last_cut_pixels(), static_cast<std::size_t>(w * h / 4));
    s[1].hard = true;
    (void)brush.repaint(s);
    expect_full("hard");
    s.erase(s.begin());  // label 1 loses its only scribble: full painting
    (void)brush.repaint(s);
    expect_full("remove");
    s.push_back(scribble(1, {{30, 50}, {40, 50}}));
    (void)brush.repaint(s);
    expect_full("add");
}

TEST(LazyBrush, RasterizesScribblesAndRejectsBadLabels)
{
    ImageU8 hard;
    const ImageI32 r = paint::rasterize_scribbles({scribble(2, {{10.5f, 5.5f}, {20.5f, 5.5f}}, 3.0f, true)}, 30, 10, &hard);
    EXPECT_EQ(r.at(10, 5), 2);
    EXPECT_EQ(r.at(20, 6), 2);
    EXPECT_EQ(r.at(25, 5), -1);
    EXPECT_EQ(r.at(15, 8), -1);
    EXPECT_EQ(hard.at(15, 5), 1);
    const ImageF paper(8, 8, 1, 1.0f);
    EXPECT_THROW(paint::lazybrush(paper, {scribble(3, {{1, 1}})}, 3, {}, kCpu), InvalidArgument);
}

}  // namespace
}  // namespace celkit::test

namespace celkit::test {
namespace {

TEST(FlatRender, ColoursTexturesAndTransparentPaper)
{
    // 4x1 line art: paper, paper, a half-dark line pixel, paper; labels 0 (transparent), 1 (colour),
    // 1 on the line, 2 (texture).
    ImageF lineart(4, 1, 1, 1.0f);
    lineart.at(2, 0) = 0.5f;
    ImageI32 labels(4, 1, 1, 0);
    labels.at(1, 0) = 1;
    labels.at(2, 0) = 1;
    labels.at(3, 0) = 2;
    std::vector<Label> scene_labels(3);
    scene_labels[1].kind = LabelKind::color;
    scene_labels[1].color = {1.0f, 0.5f, 0.25f};
    scene_labels[2].kind = LabelKind::texture;
    scene_labels[2].offset = {3.0f, 0.0f};  // texture pixel (0, 0) centred at image pixel (3, 0)
    std::vector<ImageF> textures(3);
    textures[2] = ImageF(2, 2, 3, 0.0f);
    textures[2].at(0, 0, 0) = 0.8f;
    textures[2].at(0, 0, 1) = 0.6f;
    textures[2].at(0, 0, 2) = 0.4f;
    const ImageF out = paint::render_flat(lineart, labels, scene_labels, textures);
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(out.at(0, 0, c), 1.0f);  // transparent: the paper
    EXPECT_FLOAT_EQ(out.at(1, 0, 1), 0.5f);
    EXPECT_FLOAT_EQ(out.at(2, 0, 0), 0.5f);   // colour times line art
    EXPECT_FLOAT_EQ(out.at(2, 0, 2), 0.125f);
    EXPECT_NEAR(out.at(3, 0, 0), 0.8f, 1e-6);  // texel centre hit exactly
    EXPECT_NEAR(out.at(3, 0, 2), 0.4f, 1e-6);
    labels.at(0, 0) = 5;
    EXPECT_THROW(paint::render_flat(lineart, labels, scene_labels, textures), InvalidArgument);
}

}  // namespace
}  // namespace celkit::test
