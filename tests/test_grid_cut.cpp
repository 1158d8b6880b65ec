// The grid min-cut of LazyBrush (engine/src/paint/grid_cut.hpp, Boost's Boykov-Kolmogorov max-flow on
// the implicit grid graph) against brute force: on small grids every labelling is enumerated, and the
// max-flow must equal the cheapest cut and the returned labelling must cost exactly that.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "paint/grid_cut.hpp"

namespace celkit::test {
namespace {

using paint::detail::GridCut;

struct Instance {
    int w, h;
    std::vector<float> right, down, source, sink;  // per pixel
};

Instance random_instance(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> cap(0.0f, 10.0f);
    std::bernoulli_distribution terminal(0.3);
    Instance in{w, h, {}, {}, {}, {}};
    const int n = w * h;
    for (int i = 0; i < n; ++i) {
        in.right.push_back(cap(rng));
        in.down.push_back(cap(rng));
        in.source.push_back(terminal(rng) ? cap(rng) : 0.0f);
        in.sink.push_back(terminal(rng) ? cap(rng) : 0.0f);
    }
    return in;
}

// Cost of a labelling (bit p set: pixel p on the source side).
double cut_cost(const Instance& in, unsigned labels)
{
    double cost = 0.0;
    auto side = [&](int p) { return (labels >> p) & 1u; };
    for (int y = 0; y < in.h; ++y)
        for (int x = 0; x < in.w; ++x) {
            const int p = y * in.w + x;
            cost += side(p) ? in.sink[p] : in.source[p];
            if (x + 1 < in.w && side(p) != side(p + 1)) cost += in.right[p];
            if (y + 1 < in.h && side(p) != side(p + in.w)) cost += in.down[p];
        }
    return cost;
}

GridCut build(const Instance& in)
{
    GridCut g(in.w, in.h);
    for (int y = 0; y < in.h; ++y)
        for (int x = 0; x < in.w; ++x) {
            const int p = y * in.w + x;
            if (x + 1 < in.w) g.set_right(x, y, in.right[p]);
            if (y + 1 < in.h) g.set_down(x, y, in.down[p]);
            g.set_terminals(x, y, in.source[p], in.sink[p]);
        }
    return g;
}

TEST(GridCut, MaxFlowEqualsBruteForceMinCut)
{
    for (auto [w, h] : {std::pair{1, 1}, std::pair{3, 1}, std::pair{1, 5}, std::pair{3, 3}, std::pair{4, 3}, std::pair{2, 6}}) {
        for (unsigned seed = 0; seed < 8; ++seed) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " seed " + std::to_string(seed));
            const Instance in = random_instance(w, h, seed * 31u + static_cast<unsigned>(w * h));
            double best = INFINITY;
            for (unsigned labels = 0; labels < (1u << (w * h)); ++labels) best = std::min(best, cut_cost(in, labels));
            GridCut g = build(in);
            const double flow = g.solve();
            EXPECT_NEAR(flow, best, 1e-3 * std::max(1.0, best));
            unsigned labels = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    if (g.source_side(x, y)) labels |= 1u << (y * w + x);
            EXPECT_NEAR(cut_cost(in, labels), best, 1e-3 * std::max(1.0, best));
        }
    }
}

TEST(GridCut, CutFollowsACheapLine)
{
    // Paper edges cost 100, the edges touching the line column 40 cost 1; terminals at x = 5 and 70.
    const int w = 81, h = 57;
    GridCut g(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x + 1 < w) g.set_right(x, y, x == 40 || x + 1 == 40 ? 1.0f : 100.0f);
            if (y + 1 < h) g.set_down(x, y, 100.0f);
            g.set_terminals(x, y, x == 5 ? 1e6f : 0.0f, x == 70 ? 1e6f : 0.0f);
        }
    EXPECT_NEAR(g.solve(), h * 1.0, 1e-3);  // one unit edge per row
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x < 40) {
                EXPECT_TRUE(g.source_side(x, y)) << x << "," << y;
            } else if (x > 40) {
                EXPECT_FALSE(g.source_side(x, y)) << x << "," << y;
            }
        }
}

}  // namespace
}  // namespace celkit::test
