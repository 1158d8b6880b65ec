// Connected components (one implementation for the depth layers' regions and equal-depth groups, the
// segmentation's regions, the transfer's label pieces and the Laplace gauge): disjoint sets, and the 4-connected components of a
// pixel grid by union with the left and upper neighbours, then one pass in scan order that numbers
// each root when it is met: components are numbered 0, 1, ... in the scan order of their first pixel.
// CPU only: the callers run on the host between passes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "celkit/core/error.hpp"

namespace celkit::ops {

// Disjoint sets over 0 .. n-1 (union-find with path halving); a set's root is its smallest member, so
// numbering roots in index order numbers the sets by their first member.
class DisjointSets {
public:
    explicit DisjointSets(std::size_t n) : parent_(n)
    {
        for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::int32_t>(i);
    }
    std::int32_t root(std::int32_t a)
    {
        while (parent_[static_cast<std::size_t>(a)] != a) {
            const std::int32_t up = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(a)])];
            parent_[static_cast<std::size_t>(a)] = up;
            a = up;
        }
        return a;
    }
    void unite(std::int32_t a, std::int32_t b)
    {
        a = root(a), b = root(b);
        if (a < b)
            parent_[static_cast<std::size_t>(b)] = a;
        else if (b < a)
            parent_[static_cast<std::size_t>(a)] = b;
    }
    // Set numbers 0, 1, ... in the order of each set's smallest member (`member`: which indices count;
    // others get -1); `first` receives each set's smallest member.
    template <class Member>
    std::vector<std::int32_t> number(Member&& member, std::vector<std::size_t>& first)
    {
        std::vector<std::int32_t> id(parent_.size(), -1);
        for (std::size_t i = 0; i < parent_.size(); ++i) {
            if (!member(i)) continue;
            const auto r = static_cast<std::size_t>(root(static_cast<std::int32_t>(i)));
            if (r == i) {
                id[i] = static_cast<std::int32_t>(first.size());
                first.push_back(i);
            } else {
                id[i] = id[r];  // r < i: already numbered
            }
        }
        return id;
    }

private:
    std::vector<std::int32_t> parent_;
};

// The 4 neighbours of pixel i of a w x h grid (row-major): left, right, up, down; one outside the grid is
// i itself, so a flood that skips visited pixels needs no bounds test.
inline std::array<std::size_t, 4> neighbours4(std::size_t i, std::size_t w, std::size_t h)
{
    const std::size_t x = i % w, y = i / w;
    return {x > 0 ? i - 1 : i, x + 1 < w ? i + 1 : i, y > 0 ? i - w : i, y + 1 < h ? i + w : i};
}

struct Components {
    std::vector<std::int32_t> id;    // per pixel, row-major: its component, or -1 for a non-member
    std::vector<std::size_t> first;  // per component: its first pixel in scan order
    std::int32_t count() const { return static_cast<std::int32_t>(first.size()); }
};

// member(p): pixel p belongs to some component; joined(a, b): members a and b are in one component,
// b being a's right neighbour (b = a + 1, same row) or lower one (b = a + w; with w = 1 also a + 1).
template <class Member, class Joined>
Components components4(int w, int h, Member&& member, Joined&& joined)
{
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    if (w < 0 || h < 0 || n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InvalidArgument("components: grid of " + std::to_string(w) + "x" + std::to_string(h) + " is too large");
    std::vector<std::uint8_t> in(n, 0);
    DisjointSets sets(n);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
            if (!member(i)) continue;
            in[i] = 1;
            const auto si = static_cast<std::int32_t>(i);
            const auto up = static_cast<std::size_t>(w);
            if (x > 0 && in[i - 1] && joined(i - 1, i)) sets.unite(si, si - 1);
            if (y > 0 && in[i - up] && joined(i - up, i)) sets.unite(si, si - w);
        }
    Components out;
    out.id = sets.number([&](std::size_t i) { return in[i] != 0; }, out.first);
    return out;
}

}  // namespace celkit::ops
