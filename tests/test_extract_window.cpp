// Fragment extraction's window (segment/extract.cpp): the two distance fields are computed on a window
// around the selection only when that decides every pixel as the whole grid would; a synthetic label map
// embedded in a far larger page must give the fragment of the small grid, thin outlines on the window and
// an outline thicker than its margin back on the whole grid.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "celkit/segment/extract.hpp"

namespace celkit::test {
namespace {

// A synthetic dense label map: a frame of region 1 (the page) around outline, the selected disk
// (region 2) ringed by an outline of `ring` dense pixels, a neighbour rectangle (region 3) across it.
segment::Segmentation synthetic_labels(int w, int h, int ring, int pad)
{
    segment::Segmentation s;
    s.supersample = 4;
    s.regions.resize(3);
    const int W = w + 2 * pad, H = h + 2 * pad;
    s.dense_labels = ImageI32(W, H, 1);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int lx = x - pad, ly = y - pad;
            std::int32_t l = 1;
            if (lx >= 12 && ly >= 12 && lx < w - 12 && ly < h - 12) {
                const double r = std::hypot(lx - 0.4 * w, ly - 0.5 * h);
                l = r < 0.16 * w ? 2 : r < 0.16 * w + ring ? 0 : lx > 0.72 * w ? 3 : 0;
            }
            s.dense_labels.at(x, y) = l;
        }
    return s;
}

TEST(Extract, TheWindowAroundTheSelectionDecidesAsTheWholeGrid)
{
    // Embedded in a page far larger than the selection, the fields are computed on a window around
    // it (rings 6 and 30), or for an outline thicker than the window's margin on the whole grid again
    // (ring 700); the fragment must be the one of the small grid, which the window covers whole.
    for (const int ring : {6, 30, 700}) {
        SCOPED_TRACE("ring " + std::to_string(ring));
        const int w = 301 + 2 * ring, h = 357 + 2 * ring, pad = 400;
        const segment::Segmentation small = synthetic_labels(w, h, ring, 0), big = synthetic_labels(w, h, ring, pad);
        const segment::Fragment a = segment::extract_fragment(small, {2}, ops::Exec::cpu());
        const segment::Fragment b = segment::extract_fragment(big, {2}, ops::Exec::cpu());
        EXPECT_EQ(a.outline_thickness, b.outline_thickness);
        EXPECT_EQ(a.medial_pixels, b.medial_pixels);
        EXPECT_GT(a.medial_pixels, 0);
        long outside = 0, differ = 0, in = 0;
        for (int y = 0; y < big.dense_labels.height(); ++y)
            for (int x = 0; x < big.dense_labels.width(); ++x) {
                const int lx = x - pad, ly = y - pad;
                const bool inside = lx >= 0 && ly >= 0 && lx < w && ly < h;
                if (!inside) {
                    outside += b.dense_mask.at(x, y);
                    continue;
                }
                differ += a.dense_mask.at(lx, ly) != b.dense_mask.at(x, y);
                in += a.dense_mask.at(lx, ly);
            }
        EXPECT_EQ(outside, 0);
        EXPECT_EQ(differ, 0);
        EXPECT_GT(in, 1000);
    }
}

}  // namespace
}  // namespace celkit::test
