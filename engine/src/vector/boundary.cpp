// Crack-edge boundary tracing (vector/boundary.hpp). Directions 0 +x, 1 +y, 2 -x, 3 -y; a crack is
// an edge of the vertex lattice, on the boundary when the pixels on its two sides are different faces.
#include <array>

#include "celkit/vector/boundary.hpp"

namespace celkit::vector {

namespace {

constexpr std::array<int, 4> kDx{1, 0, -1, 0}, kDy{0, 1, 0, -1};

class Lattice {
public:
    explicit Lattice(const ImageI32& faces)
        : faces_(faces),
          w_(faces.width()),
          h_(faces.height()),
          visited_h_(static_cast<std::size_t>(w_) * (h_ + 1), false),
          visited_v_(static_cast<std::size_t>(w_ + 1) * h_, false)
    {
    }

    int width() const { return w_; }
    int height() const { return h_; }

    int face(int x, int y) const { return x < 0 || y < 0 || x >= w_ || y >= h_ ? -1 : faces_.at(x, y); }

    // Faces left and right of the crack leaving vertex (x, y) in direction d (left as seen on screen).
    std::array<int, 2> sides(int x, int y, int d) const
    {
        switch (d) {
            case 0:
                return {face(x, y - 1), face(x, y)};
            case 1:
                return {face(x, y), face(x - 1, y)};
            case 2:
                return {face(x - 1, y), face(x - 1, y - 1)};
            default:
                return {face(x - 1, y - 1), face(x, y - 1)};
        }
    }
    bool edge(int x, int y, int d) const
    {
        // A crack running along the outside of the image has void on both sides.
        if ((d == 0 && x >= w_) || (d == 2 && x <= 0) || (d == 1 && y >= h_) || (d == 3 && y <= 0)) return false;
        const auto s = sides(x, y, d);
        return s[0] != s[1];
    }
    int degree(int x, int y) const
    {
        int n = 0;
        for (int d = 0; d < 4; ++d) n += edge(x, y, d);
        return n;
    }

    std::vector<bool>::reference visited(int x, int y, int d)
    {
        switch (d) {
            case 0:
                return visited_h_[static_cast<std::size_t>(y) * w_ + x];
            case 2:
                return visited_h_[static_cast<std::size_t>(y) * w_ + (x - 1)];
            case 1:
                return visited_v_[static_cast<std::size_t>(y) * (w_ + 1) + x];
            default:
                return visited_v_[static_cast<std::size_t>(y - 1) * (w_ + 1) + x];
        }
    }

    // Walks from (x, y) in direction d through degree-2 vertices until a junction, or back to the
    // start (a closed loop). At a degree-2 vertex the two faces stay on the same sides.
    CrackChain walk(int x, int y, int d)
    {
        CrackChain c;
        const auto s = sides(x, y, d);
        c.left = s[0];
        c.right = s[1];
        const LatticePoint start{x, y};
        c.vertices.push_back(start);
        for (;;) {
            visited(x, y, d) = true;
            x += kDx[d];
            y += kDy[d];
            c.vertices.push_back({x, y});
            if ((x == 0 || x == w_) && (y == 0 || y == h_))
                c.pinned.push_back(static_cast<std::int32_t>(c.vertices.size() - 1));
            if (LatticePoint{x, y} == start) {
                c.closed = degree(x, y) == 2;
                return c;
            }
            if (degree(x, y) != 2) return c;
            const int back = (d + 2) % 4;
            for (int e = 0; e < 4; ++e)
                if (e != back && edge(x, y, e)) {
                    d = e;
                    break;
                }
        }
    }

private:
    const ImageI32& faces_;
    int w_, h_;
    std::vector<bool> visited_h_;  // crack (x, y)-(x+1, y), index y * w + x
    std::vector<bool> visited_v_;  // crack (x, y)-(x, y+1), index y * (w + 1) + x
};

}  // namespace

std::vector<CrackChain> trace_boundaries(const ImageI32& faces)
{
    Lattice lattice(faces);
    const int w = lattice.width(), h = lattice.height();
    const std::int32_t* f = faces.data().data();
    std::vector<CrackChain> chains;
    // Junction to junction first, so that no chain starts in the middle of a boundary. Inside the
    // image a vertex is on a boundary only where its four pixels are not one face: most are skipped
    // on a row-pointer test.
    for (int y = 0; y <= h; ++y) {
        const bool inner_row = y > 0 && y < h;
        const std::int32_t* up = inner_row ? f + static_cast<std::size_t>(y - 1) * w : nullptr;
        const std::int32_t* down = inner_row ? up + w : nullptr;
        for (int x = 0; x <= w; ++x) {
            if (inner_row && x > 0 && x < w) {
                const std::int32_t a = up[x - 1], b = up[x], c = down[x - 1], d = down[x];
                if ((a != b) + (b != d) + (d != c) + (c != a) < 3) continue;
            } else if (lattice.degree(x, y) < 3) {
                continue;
            }
            for (int d = 0; d < 4; ++d)
                if (lattice.edge(x, y, d) && !lattice.visited(x, y, d)) chains.push_back(lattice.walk(x, y, d));
        }
    }
    // What is left are loops through degree-2 vertices only; each has a horizontal crack.
    for (int y = 0; y <= h; ++y) {
        const std::int32_t* up = y > 0 ? f + static_cast<std::size_t>(y - 1) * w : nullptr;
        const std::int32_t* down = y < h ? f + static_cast<std::size_t>(y) * w : nullptr;
        for (int x = 0; x < w; ++x) {
            const std::int32_t a = up ? up[x] : -1, b = down ? down[x] : -1;
            if (a != b && !lattice.visited(x, y, 0)) chains.push_back(lattice.walk(x, y, 0));
        }
    }
    return chains;
}

}  // namespace celkit::vector
