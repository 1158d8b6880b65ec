// Faces of vectorization (vector/faces.hpp): outline components against a plain flood fill on random
// masks, diagonal steps that join a thin line into one shape, and specks that join the face around them.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>
#include <vector>

#include "celkit/vector/faces.hpp"

namespace celkit::test {
namespace {

// label_faces' union-find over row runs against a plain flood fill, on random outline masks (U shapes
// and spirals join late in the scan), with and without a fragment's keep list and outline mask. The
// reference closes each diagonal step of the outline by the rule of faces.hpp, then fills 4-connected.
TEST(Faces, OutlineComponentsMatchAFloodFill)
{
    std::mt19937 rng(7);
    for (int trial = 0; trial < 12; ++trial) {
        const int w = 37 + trial, h = 29 + 2 * trial, regions = 3;
        ImageI32 labels(w, h, 1, 0);
        ImageU8 mask(w, h, 1, 0);
        std::uniform_int_distribution<int> pick(0, 2 * regions);
        for (auto& v : labels.data()) v = std::max(0, pick(rng) - regions);  // about half outline
        for (auto& m : mask.data()) m = static_cast<std::uint8_t>(pick(rng) % 3 != 0);
        const bool fragment = trial % 2 == 1;
        std::vector<bool> keep;
        if (fragment) keep = {false, true, false, true};
        const vector::FaceMap f = vector::label_faces(labels, regions, keep, fragment ? &mask : nullptr);

        auto outline = [&](int x, int y) { return labels.at(x, y) == 0 && (!fragment || mask.at(x, y)); };
        auto region_kept = [&](int x, int y) {
            const int l = labels.at(x, y);
            return l > 0 && (!fragment || keep[static_cast<std::size_t>(l)]);
        };
        ImageU8 in(w, h, 1, 0);  // outline, and the pixels that close its diagonal steps
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) in.at(x, y) = outline(x, y);
        for (int y = 0; y + 1 < h; ++y)
            for (int x = 0; x + 1 < w; ++x) {
                const bool a = outline(x, y), b = outline(x + 1, y), c = outline(x, y + 1), d = outline(x + 1, y + 1);
                std::pair<int, int> upper, lower;
                if (a && d && !b && !c)
                    upper = {x + 1, y}, lower = {x, y + 1};
                else if (b && c && !a && !d)
                    upper = {x, y}, lower = {x + 1, y + 1};
                else
                    continue;
                if (!fragment || region_kept(upper.first, upper.second))
                    in.at(upper.first, upper.second) = 1;
                else if (region_kept(lower.first, lower.second))
                    in.at(lower.first, lower.second) = 1;
            }

        ImageI32 want(w, h, 1, -1);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (!in.at(x, y) && region_kept(x, y)) want.at(x, y) = labels.at(x, y) - 1;
        int next = regions;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (!in.at(x, y) || want.at(x, y) != -1) continue;
                std::vector<std::pair<int, int>> stack{{x, y}};
                want.at(x, y) = next;
                while (!stack.empty()) {
                    const auto [px, py] = stack.back();
                    stack.pop_back();
                    for (auto [qx, qy] : {std::pair{px - 1, py}, {px + 1, py}, {px, py - 1}, {px, py + 1}})
                        if (qx >= 0 && qy >= 0 && qx < w && qy < h && in.at(qx, qy) && want.at(qx, qy) == -1) {
                            want.at(qx, qy) = next;
                            stack.push_back({qx, qy});
                        }
                }
                ++next;
            }
        ASSERT_EQ(f.region.size(), static_cast<std::size_t>(next)) << "trial " << trial;
        for (int id = regions; id < next; ++id) EXPECT_EQ(f.region[static_cast<std::size_t>(id)], 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                ASSERT_EQ(f.faces.at(x, y), want.at(x, y)) << "trial " << trial << " at " << x << "," << y;
    }
}

// A one-pixel line at 45 and at about 27 degrees (dominoes touching at corners) between two regions:
// each is one outline shape, not a string of single pixels or dominoes.
TEST(Faces, DiagonalStepsJoinAThinLineIntoOneShape)
{
    const int w = 41, h = 30;
    ImageI32 labels(w, h, 1, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x > y + 5) labels.at(x, y) = 2;  // region 2 right of the 45-degree line
        }
    for (int i = 0; i + 5 < w && i < 12; ++i) labels.at(i + 5, i) = 0;  // 45 degrees, rows 0..11
    for (int x = 0; x < 32; ++x) labels.at(x, 14 + x / 2) = 0;          // dominoes, rows 14..29
    const vector::FaceMap f = vector::label_faces(labels, 2, {}, nullptr);
    std::set<int> outline_faces;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (labels.at(x, y) == 0) outline_faces.insert(f.faces.at(x, y));
    EXPECT_EQ(outline_faces.size(), 2u);  // one shape per line
    for (int id : outline_faces) EXPECT_EQ(f.region[static_cast<std::size_t>(id)], 0);
}

// Outline specks of at most max_speck pixels inside a region join that region's face; a larger one,
// and a speck touching two regions, behave as the rule says (the face it touches most).
TEST(Faces, SpecksJoinTheFaceTheyTouchMost)
{
    const int w = 24, h = 12;
    ImageI32 labels(w, h, 1, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 12; x < w; ++x) labels.at(x, y) = 2;
    labels.at(3, 3) = 0;                                      // 1 px inside region 1
    labels.at(6, 6) = labels.at(7, 6) = 0;                    // 2 px inside region 1
    labels.at(3, 9) = labels.at(4, 9) = labels.at(5, 9) = 0;  // 3 px: kept
    labels.at(11, 2) = labels.at(12, 2) = 0;                  // on the seam: 3 contacts with 1 and 3 with 2
    labels.at(12, 8) = labels.at(13, 8) = 0;                  // 2 px: 2 contacts with region 1, 4 with region 2
    const vector::FaceMap f = vector::label_faces(labels, 2, {}, nullptr, 2);
    EXPECT_EQ(f.faces.at(3, 3), 0);
    EXPECT_EQ(f.faces.at(6, 6), 0);
    EXPECT_EQ(f.faces.at(7, 6), 0);
    EXPECT_EQ(f.faces.at(11, 2), 0);  // a tie goes to the lower face id
    EXPECT_EQ(f.faces.at(12, 2), 0);
    EXPECT_EQ(f.faces.at(12, 8), 1);
    EXPECT_EQ(f.faces.at(13, 8), 1);
    ASSERT_EQ(f.region.size(), 3u);  // two regions and the one kept outline shape
    EXPECT_EQ(f.faces.at(3, 9), 2);
    EXPECT_EQ(f.faces.at(5, 9), 2);
    EXPECT_EQ(f.region[2], 0);
    const vector::FaceMap none = vector::label_faces(labels, 2, {}, nullptr, 0);  // 0: no specks
    EXPECT_EQ(none.region.size(), 7u);
}

}  // namespace
}  // namespace celkit::test
