// The min-cut of LazyBrush (engine/src/paint/cut_graph.hpp, Boost's Boykov-Kolmogorov max-flow on a
// CSR graph) against brute force: on small grids and random sparse graphs with parallel edges every
// labelling is enumerated, and the max-flow must equal the cheapest cut and the returned labelling
// must cost exactly that.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "paint/cut_graph.hpp"

namespace celkit::test {
namespace {

using paint::detail::CutGraph;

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

CutGraph build(const Instance& in)
{
    CutGraph g(static_cast<std::size_t>(in.w * in.h));
    for (int y = 0; y < in.h; ++y)
        for (int x = 0; x < in.w; ++x) {
            const int p = y * in.w + x;
            if (x + 1 < in.w) g.add_edge(p, p + 1, in.right[p]);
            if (y + 1 < in.h) g.add_edge(p, p + in.w, in.down[p]);
            g.add_terminals(p, in.source[p], in.sink[p]);
        }
    return g;
}

TEST(CutGraph, MaxFlowEqualsBruteForceMinCutOnGrids)
{
    for (auto [w, h] : {std::pair{1, 1}, std::pair{3, 1}, std::pair{1, 5}, std::pair{3, 3}, std::pair{4, 3}, std::pair{2, 6}}) {
        for (unsigned seed = 0; seed < 8; ++seed) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " seed " + std::to_string(seed));
            const Instance in = random_instance(w, h, seed * 31u + static_cast<unsigned>(w * h));
            double best = INFINITY;
            for (unsigned labels = 0; labels < (1u << (w * h)); ++labels) best = std::min(best, cut_cost(in, labels));
            CutGraph g = build(in);
            const double flow = g.solve();
            EXPECT_NEAR(flow, best, 1e-3 * std::max(1.0, best));
            unsigned labels = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    if (g.source_side(y * w + x)) labels |= 1u << (y * w + x);
            EXPECT_NEAR(cut_cost(in, labels), best, 1e-3 * std::max(1.0, best));
        }
    }
}

// Random sparse graphs with parallel edges and terminal links added twice (as LazyBrush's contracted
// paper nodes get them): the flow is the brute-force min cut.
TEST(CutGraph, MaxFlowEqualsBruteForceMinCutOnSparseGraphs)
{
    for (unsigned seed = 0; seed < 24; ++seed) {
        std::mt19937 rng(seed);
        const int n = 2 + static_cast<int>(seed % 11);
        std::uniform_int_distribution<int> node(0, n - 1);
        std::uniform_real_distribution<float> cap(0.0f, 10.0f);
        struct E { int a, b; float c; };
        std::vector<E> edges;
        std::vector<float> src(n, 0.0f), snk(n, 0.0f);
        CutGraph g(static_cast<std::size_t>(n));
        for (int k = 0; k < 3 * n; ++k) {
            const int a = node(rng), b = node(rng);
            if (a == b) continue;
            edges.push_back({a, b, cap(rng)});
            g.add_edge(a, b, edges.back().c);
        }
        for (int k = 0; k < n; ++k) {
            const int p = node(rng);
            const float s = k % 2 ? cap(rng) : 0.0f, t = k % 3 ? cap(rng) : 0.0f;
            src[p] += s, snk[p] += t;
            g.add_terminals(p, s, t);
        }
        auto cost = [&](unsigned labels) {
            double c = 0.0;
            for (int p = 0; p < n; ++p) c += (labels >> p) & 1u ? snk[p] : src[p];
            for (const E& e : edges)
                if (((labels >> e.a) & 1u) != ((labels >> e.b) & 1u)) c += e.c;
            return c;
        };
        double best = INFINITY;
        for (unsigned labels = 0; labels < (1u << n); ++labels) best = std::min(best, cost(labels));
        SCOPED_TRACE("seed " + std::to_string(seed));
        EXPECT_NEAR(g.solve(), best, 1e-3 * std::max(1.0, best));
        unsigned labels = 0;
        for (int p = 0; p < n; ++p)
            if (g.source_side(p)) labels |= 1u << p;
        EXPECT_NEAR(cost(labels), best, 1e-3 * std::max(1.0, best));
    }
}

TEST(CutGraph, CutFollowsACheapLine)
{
    // Paper edges cost 100, the edges touching the line column 40 cost 1; terminals at x = 5 and 70.
    const int w = 81, h = 57;
    CutGraph g(w * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int p = y * w + x;
            if (x + 1 < w) g.add_edge(p, p + 1, x == 40 || x + 1 == 40 ? 1.0f : 100.0f);
            if (y + 1 < h) g.add_edge(p, p + w, 100.0f);
            g.add_terminals(p, x == 5 ? 1e6f : 0.0f, x == 70 ? 1e6f : 0.0f);
        }
    EXPECT_NEAR(g.solve(), h * 1.0, 1e-3);  // one unit edge per row
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x < 40) {
                EXPECT_TRUE(g.source_side(y * w + x)) << x << "," << y;
            } else if (x > 40) {
                EXPECT_FALSE(g.source_side(y * w + x)) << x << "," << y;
            }
        }
}

}  // namespace
}  // namespace celkit::test
