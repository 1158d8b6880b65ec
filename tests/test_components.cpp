// Connected components (ops/components.hpp) against a brute-force flood fill on random grids, thin
// ones included (a 1-wide grid's vertical neighbour is also index + 1), and the scan-order numbering.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "celkit/ops/components.hpp"

namespace celkit::test {
namespace {

// Flood fill from each unlabelled member in scan order: component k is the k-th such start.
std::vector<std::int32_t> flood(int w, int h, const std::vector<int>& value)
{
    std::vector<std::int32_t> id(value.size(), -1);
    std::int32_t next = 0;
    for (std::size_t start = 0; start < value.size(); ++start) {
        if (value[start] < 0 || id[start] >= 0) continue;
        std::vector<std::size_t> stack{start};
        id[start] = next;
        while (!stack.empty()) {
            const std::size_t p = stack.back();
            stack.pop_back();
            const int x = static_cast<int>(p % static_cast<std::size_t>(w)), y = static_cast<int>(p / static_cast<std::size_t>(w));
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
                const std::size_t q = static_cast<std::size_t>(ny[k]) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx[k]);
                if (value[q] == value[p] && id[q] < 0) id[q] = next, stack.push_back(q);
            }
        }
        ++next;
    }
    return id;
}

TEST(Components, MatchTheFloodFillOnRandomGrids)
{
    std::mt19937 rng(7);
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {1, 37}, {41, 1}, {17, 5}, {64, 48}, {333, 257}}) {
        for (const int values : {2, 3}) {
            std::vector<int> v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
            for (int& x : v) x = static_cast<int>(rng() % static_cast<unsigned>(values + 1)) - 1;  // -1: no member
            const ops::Components c = ops::components4(
                w, h, [&](std::size_t p) { return v[p] >= 0; }, [&](std::size_t a, std::size_t b) { return v[a] == v[b]; });
            const std::vector<std::int32_t> expected = flood(w, h, v);
            ASSERT_EQ(c.id, expected) << w << "x" << h;
            std::vector<std::size_t> first;  // each component's first pixel in scan order
            for (std::size_t p = 0; p < expected.size(); ++p)
                if (expected[p] >= 0 && static_cast<std::size_t>(expected[p]) == first.size()) first.push_back(p);
            EXPECT_EQ(c.first, first);
        }
    }
}

TEST(Components, DisjointSetsNumberSetsByTheirFirstMember)
{
    ops::DisjointSets sets(6);
    sets.unite(4, 1);
    sets.unite(5, 2);
    sets.unite(2, 4);
    std::vector<std::size_t> first;
    const std::vector<std::int32_t> id = sets.number([](std::size_t i) { return i != 3; }, first);
    EXPECT_EQ(id, (std::vector<std::int32_t>{0, 1, 1, -1, 1, 1}));
    EXPECT_EQ(first, (std::vector<std::size_t>{0, 1}));
}

}  // namespace
}  // namespace celkit::test
