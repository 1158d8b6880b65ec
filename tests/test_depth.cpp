// Depth layering (render/depth.hpp) on a synthetic figure: chains, equal groups and unconstrained
// neighbours get the levels the rules give; every refusal (cycles of 2 and 3 constraints, through an
// equal constraint too, transparent fronts, self constraints, points outside) names exactly the
// constraints involved; regions match a brute-force flood fill; a 2000x2000 image with half a million
// regions and one serpentine region (deep for a recursive fill) runs in well under a second.
#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "celkit/render/depth.hpp"

namespace celkit::test {
namespace {

using render::DepthLayers;
using render::resolve_depth;

enum : int { paper, body, arm, head, button, floor_label };

std::vector<Label> figure_labels()
{
    auto opaque = [](const char* name) { return Label{name, LabelKind::color, {0.5f, 0.5f, 0.5f}}; };
    return {Label{"paper"}, opaque("body"), opaque("arm"), opaque("head"), opaque("button"), opaque("floor")};
}

// 97x61 paper with a body rectangle, an arm rectangle over its right half reaching out onto the paper,
// a head disc, two button discs of one label on the body (two regions) and a floor strip under the body.
ImageI32 figure()
{
    ImageI32 l(97, 61, 1, paper);
    auto disc = [](int x, int y, float cx, float cy, float r) { return std::hypot(x + 0.5f - cx, y + 0.5f - cy) < r; };
    for (int y = 0; y < 61; ++y)
        for (int x = 0; x < 97; ++x) {
            int& v = l.at(x, y);
            if (x >= 20 && x < 60 && y >= 15 && y < 55) v = body;
            if (x >= 40 && x < 80 && y >= 25 && y < 35) v = arm;
            if (disc(x, y, 75, 12, 8)) v = head;
            if (disc(x, y, 28, 45, 3) || disc(x, y, 50, 45, 3)) v = button;
            if (y >= 55) v = floor_label;
        }
    return l;
}

// Points inside each part.
const ScenePoint kPaper{5.5f, 5.5f}, kBody{25.5f, 20.5f}, kArm{70.5f, 30.5f}, kHead{75.0f, 12.0f},
    kButton1{28.0f, 45.0f}, kButton2{50.0f, 45.0f}, kFloor{50.5f, 58.5f};

DepthConstraint over(ScenePoint front, ScenePoint back)
{
    return {DepthKind::front_back, front, back, {}};
}
DepthConstraint same(std::vector<ScenePoint> points)
{
    return {DepthKind::equal, {}, {}, std::move(points)};
}

int region(const DepthLayers& d, ScenePoint p)
{
    return d.region.at(int(p.x), int(p.y));
}
int level(const DepthLayers& d, ScenePoint p)
{
    return d.level[region(d, p)];
}

DepthLayers resolve(const std::vector<DepthConstraint>& c)
{
    return resolve_depth(figure(), figure_labels(), c);
}

// The message of the InvalidArgument that resolving `c` throws ("" and a failure if none).
std::string depth_error(const std::vector<DepthConstraint>& c)
{
    try {
        resolve(c);
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InvalidArgument";
    return {};
}

// The indices n of every "depth[n]" in a message.
std::set<int> named_constraints(const std::string& message)
{
    std::set<int> out;
    for (std::size_t at = message.find("depth["); at != std::string::npos; at = message.find("depth[", at + 1))
        out.insert(std::stoi(message.substr(at + 6)));
    return out;
}

TEST(Depth, RegionsOfTheFigure)
{
    const DepthLayers d = resolve({});
    ASSERT_EQ(d.label.size(), 7u);  // paper, head, body, arm, two buttons, floor
    EXPECT_EQ(region(d, kPaper), 0);
    EXPECT_NE(region(d, kButton1), region(d, kButton2));
    EXPECT_EQ(d.label[region(d, kButton1)], button);
    EXPECT_EQ(d.label[region(d, kButton2)], button);
    EXPECT_EQ(d.label[region(d, kArm)], arm);
    // No constraints: every group is its own, paper at 0 and everything else at 1.
    EXPECT_EQ(std::set<int>(d.group.begin(), d.group.end()).size(), 7u);
    for (std::size_t r = 0; r < d.label.size(); ++r) EXPECT_EQ(d.level[r], d.label[r] == paper ? 0 : 1);
    EXPECT_EQ(d.max_level, 1);
}

TEST(Depth, RegionsMatchBruteForceFloodFill)
{
    std::mt19937 rng(7);
    ImageI32 l(41, 29, 1);
    for (int& v : l.data()) v = int(rng() % 3);
    const std::vector<Label> labels{Label{"a", LabelKind::color}, Label{"b", LabelKind::color}, Label{"c"}};
    const DepthLayers d = resolve_depth(l, labels, {});
    // Flood fill from each pixel not yet seen, in scan order: ids must come out the same.
    ImageI32 expected(41, 29, 1, -1);
    int regions = 0;
    for (int y0 = 0; y0 < 29; ++y0)
        for (int x0 = 0; x0 < 41; ++x0) {
            if (expected.at(x0, y0) >= 0) continue;
            std::deque<std::pair<int, int>> queue{{x0, y0}};
            expected.at(x0, y0) = regions;
            while (!queue.empty()) {
                const auto [x, y] = queue.front();
                queue.pop_front();
                for (auto [nx, ny] : {std::pair{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}})
                    if (nx >= 0 && nx < 41 && ny >= 0 && ny < 29 && expected.at(nx, ny) < 0 &&
                        l.at(nx, ny) == l.at(x0, y0)) {
                        expected.at(nx, ny) = regions;
                        queue.push_back({nx, ny});
                    }
            }
            ++regions;
        }
    ASSERT_EQ(int(d.label.size()), regions);
    for (int y = 0; y < 29; ++y)
        for (int x = 0; x < 41; ++x) {
            ASSERT_EQ(d.region.at(x, y), expected.at(x, y)) << x << ", " << y;
            EXPECT_EQ(d.label[d.region.at(x, y)], l.at(x, y));
            EXPECT_EQ(d.level[d.region.at(x, y)], l.at(x, y) == 2 ? 0 : 1);
        }
}

TEST(Depth, ChainGivesIncreasingLevels)
{
    // arm > body > floor; the floor touches only constrained regions and paper, so it is the sink at 1.
    const DepthLayers d = resolve({over(kArm, kBody), over(kBody, kFloor)});
    EXPECT_EQ(level(d, kFloor), 1);
    EXPECT_EQ(level(d, kBody), 2);
    EXPECT_EQ(level(d, kArm), 3);
    EXPECT_EQ(level(d, kButton1), 1);  // unconstrained, behind the body
    EXPECT_EQ(level(d, kHead), 1);     // unconstrained, touches only paper
    EXPECT_EQ(level(d, kPaper), 0);
    EXPECT_EQ(d.max_level, 3);
}

TEST(Depth, LevelsAreLongestPaths)
{
    // arm > floor directly and through the body: the longer chain decides.
    const DepthLayers d = resolve({over(kArm, kFloor), over(kBody, kFloor), over(kArm, kBody)});
    EXPECT_EQ(level(d, kFloor), 1);
    EXPECT_EQ(level(d, kBody), 2);
    EXPECT_EQ(level(d, kArm), 3);
}

TEST(Depth, EqualGroupsShareLevel)
{
    // The buttons are one group in front of the body; the head is made equal to the arm.
    const DepthLayers d = resolve({same({kButton1, kButton2}), over(kButton2, kBody), same({kHead, kArm, kArm})});
    EXPECT_EQ(d.group[region(d, kButton1)], d.group[region(d, kButton2)]);
    EXPECT_EQ(d.group[region(d, kHead)], d.group[region(d, kArm)]);
    EXPECT_NE(d.group[region(d, kButton1)], d.group[region(d, kBody)]);
    EXPECT_NE(d.group[region(d, kBody)], d.group[region(d, kFloor)]);
    EXPECT_EQ(std::set<int>(d.group.begin(), d.group.end()).size(), 5u);
    // The body touches the unconstrained floor, so it is at 2 and the buttons at 3.
    EXPECT_EQ(level(d, kBody), 2);
    EXPECT_EQ(level(d, kButton1), 3);
    EXPECT_EQ(level(d, kButton2), 3);
    // Head and arm touch only paper and constrained regions: both at 1.
    EXPECT_EQ(level(d, kArm), 1);
    EXPECT_EQ(level(d, kHead), 1);
}

TEST(Depth, UnconstrainedLiesBehindConstrainedNeighbours)
{
    struct Case {
        std::vector<DepthConstraint> constraints;
        bool has_unconstrained_neighbour;
    };
    const std::vector<Case> cases{{{over(kArm, kBody)}, true},
                                  {{same({kArm, kBody})}, true},
                                  {{over(kHead, kPaper)}, false},  // the head touches only paper
                                  {{over(kButton1, kFloor)}, true}};
    for (const Case& c : cases) {
        const DepthLayers d = resolve(c.constraints);
        std::set<int> constrained;
        for (const DepthConstraint& k : c.constraints)
            for (ScenePoint p : k.kind == DepthKind::equal ? k.equal : std::vector{k.front, k.back})
                if (d.label[region(d, p)] != paper) constrained.insert(region(d, p));
        int pairs = 0;
        auto check = [&](int a, int b) {
            for (auto [near, far] : {std::pair{a, b}, {b, a}})
                if (constrained.count(near) && !constrained.count(far) && d.label[far] != paper) {
                    EXPECT_GT(d.level[near], d.level[far]);
                    ++pairs;
                }
        };
        for (int y = 0; y < d.region.height(); ++y)
            for (int x = 0; x < d.region.width(); ++x) {
                if (x + 1 < d.region.width()) check(d.region.at(x, y), d.region.at(x + 1, y));
                if (y + 1 < d.region.height()) check(d.region.at(x, y), d.region.at(x, y + 1));
            }
        EXPECT_EQ(pairs > 0, c.has_unconstrained_neighbour);
        for (std::size_t r = 0; r < d.label.size(); ++r) {
            if (d.label[r] == paper)
                EXPECT_EQ(d.level[r], 0);
            else
                EXPECT_GE(d.level[r], 1);
        }
    }
    const DepthLayers d = resolve({same({kArm, kBody})});
    EXPECT_EQ(level(d, kBody), 2);  // in front of the floor and the buttons
    EXPECT_EQ(level(d, kArm), 2);
    EXPECT_EQ(level(d, kFloor), 1);
    EXPECT_EQ(level(d, kButton2), 1);
}

TEST(Depth, TransparentIsFarthest)
{
    // A back on paper is allowed and changes nothing; the head is constrained but has no opaque neighbour.
    const DepthLayers d = resolve({over(kHead, kPaper)});
    EXPECT_EQ(level(d, kPaper), 0);
    EXPECT_EQ(level(d, kHead), 1);
    // An image that is all paper.
    const DepthLayers empty = resolve_depth(ImageI32(5, 3, 1, paper), figure_labels(), {});
    EXPECT_EQ(empty.label.size(), 1u);
    EXPECT_EQ(empty.level[0], 0);
    EXPECT_EQ(empty.max_level, 0);
}

TEST(Depth, TwoCycleRefused)
{
    const std::string m = depth_error({over(kArm, kBody), over(kHead, kFloor), over(kBody, kArm)});
    EXPECT_EQ(m,
              "depth constraints contradict each other: depth[0] (front (70.5, 30.5) \"arm\" over back (25.5, 20.5) "
              "\"body\"), depth[2] (front (25.5, 20.5) \"body\" over back (70.5, 30.5) \"arm\") form a cycle");
}

TEST(Depth, ThreeCycleRefused)
{
    // depth[0] leads into the cycle from the head and is not part of it; depth[4] hangs off it.
    const std::vector<DepthConstraint> c{over(kHead, kArm), over(kArm, kBody), over(kFloor, kArm), over(kBody, kFloor),
                                         over(kBody, kButton1)};
    const std::string m = depth_error(c);
    EXPECT_EQ(named_constraints(m), (std::set<int>{1, 2, 3})) << m;
    EXPECT_EQ(m.find("depth constraints contradict each other: depth[1] (front"), 0u) << m;
    EXPECT_NE(m.find("depth[3] (front (25.5, 20.5) \"body\" over back (50.5, 58.5) \"floor\"), depth[2]"),
              std::string::npos)
        << m;
    // The message does not depend on where the search starts: the same cycle listed in another order.
    const std::string again = depth_error({c[4], c[3], c[2], c[1], c[0]});
    EXPECT_EQ(named_constraints(again), (std::set<int>{1, 2, 3})) << again;
}

TEST(Depth, CycleThroughEqualNamesTheEqualConstraint)
{
    // arm > body, body = head (depth[2]), head > arm; depth[1] is an unrelated equal.
    const std::string m =
        depth_error({over(kArm, kBody), same({kButton1, kButton2}), same({kFloor, kBody, kHead}), over(kHead, kArm)});
    EXPECT_EQ(named_constraints(m), (std::set<int>{0, 2, 3})) << m;
    EXPECT_NE(m.find("depth[2] (equal (25.5, 20.5) \"body\" and (75, 12) \"head\")"), std::string::npos) << m;
}

TEST(Depth, FrontOrEqualOnTransparentRefused)
{
    EXPECT_EQ(depth_error({over(kArm, kBody), over({3, 2}, kBody)}),
              "depth[1].front: (3, 2) lies on transparent label \"paper\", which is always farthest");
    EXPECT_EQ(depth_error({same({kArm, kPaper})}),
              "depth[0].equal[1]: (5.5, 5.5) lies on transparent label \"paper\", which is always farthest");
}

TEST(Depth, SelfConstraintsRefused)
{
    EXPECT_EQ(depth_error({over(kArm, kBody), over(kBody, {30.5f, 50.5f})}),
              "depth[1]: front and back lie in the same region (label \"body\")");
    // Two regions made equal (the buttons, and the head joined to the floor through the arm).
    EXPECT_EQ(depth_error({same({kButton1, kButton2}), over(kButton1, kButton2)}),
              "depth[1]: front (28, 45) \"button\" and back (50, 45) \"button\" lie in regions made equal by depth[0]");
    const std::string m =
        depth_error({same({kHead, kArm}), over(kBody, kPaper), same({kArm, kFloor}), over(kFloor, kHead)});
    EXPECT_NE(m.find("depth[3]: front (50.5, 58.5) \"floor\""), std::string::npos) << m;
    EXPECT_NE(m.find("made equal by depth[2], depth[0]"), std::string::npos) << m;
}

TEST(Depth, BadInputRefused)
{
    EXPECT_EQ(depth_error({over(kArm, {97.0f, 3.0f})}), "depth[0].back: (97, 3) is outside the frame (97x61)");
    EXPECT_EQ(depth_error({over({-0.5f, 3.0f}, kArm)}), "depth[0].front: (-0.5, 3) is outside the frame (97x61)");
    EXPECT_EQ(depth_error({same({kArm})}), "depth[0].equal: needs at least two points");
    ImageI32 l = figure();
    l.at(4, 7) = 6;
    EXPECT_THROW(resolve_depth(l, figure_labels(), {}), InvalidArgument);
    EXPECT_THROW(resolve_depth(ImageI32(3, 3, 2), figure_labels(), {}), InvalidArgument);
}

TEST(Depth, DepthMapMatchesLevels)
{
    const DepthLayers d = resolve({over(kArm, kBody), over(kBody, kFloor), same({kButton1, kButton2, kHead})});
    const ImageF map = render::depth_map(d);
    ASSERT_EQ(map.width(), 97);
    ASSERT_EQ(map.height(), 61);
    ASSERT_EQ(map.channels(), 1);
    for (int y = 0; y < 61; ++y)
        for (int x = 0; x < 97; ++x) ASSERT_EQ(map.at(x, y), float(d.level[d.region.at(x, y)]));
    EXPECT_EQ(map.at(int(kArm.x), int(kArm.y)), 3.0f);
    EXPECT_EQ(map.at(0, 0), 0.0f);
}

TEST(Depth, LargeImageIsFast)
{
    // Top half: a checkerboard of 2x2 blocks (500000 regions); bottom half: one serpentine corridor
    // (label 3, even rows, joined at alternate ends) between walls (label 2, odd rows): a single region
    // 1000 rows long, deep for a recursive fill. One paper pixel splits a wall.
    const int n = 2000;
    ImageI32 l(n, n, 1);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            int& v = l.at(x, y);
            if (y < n / 2)
                v = 1 + (x / 2 + y / 2) % 2;
            else if (y % 2 == 0)
                v = 3;
            else
                v = x == ((y / 2) % 2 == 0 ? n - 1 : 0) ? 3 : 2;
        }
    l.at(n / 2, n / 2 + 1) = 0;
    const std::vector<Label> labels{Label{"paper"}, Label{"a", LabelKind::color}, Label{"b", LabelKind::color},
                                    Label{"corridor", LabelKind::color}};
    const std::vector<DepthConstraint> c{over({1, 1}, {3, 1}), over({3, 1}, {5, 1}), same({{5, 1}, {7, 1}}),
                                         over({0.5f, 1999.5f}, {5, 1999})};
    const DepthLayers d = resolve_depth(l, labels, c);  // its time is not asserted: benches measure
    EXPECT_EQ(d.label.size(), 500000u + 1u + 501u + 1u);      // checkerboard, corridor, walls, paper
    EXPECT_EQ(d.region.at(0, n / 2), d.region.at(0, n - 1));  // the corridor is one region
    EXPECT_EQ(d.level[d.region.at(5, 1)], 2);                 // behind nothing, in front of blocks below
    EXPECT_EQ(d.level[d.region.at(7, 1)], 2);
    EXPECT_EQ(d.level[d.region.at(3, 1)], 3);
    EXPECT_EQ(d.level[d.region.at(1, 1)], 4);
    EXPECT_EQ(d.level[d.region.at(5, n - 1)], 1);  // the last wall touches only the corridor
    EXPECT_EQ(d.level[d.region.at(0, n - 1)], 2);
    EXPECT_EQ(d.max_level, 4);
}

}  // namespace
}  // namespace celkit::test
