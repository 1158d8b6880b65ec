// The edges of a Laplace problem's grid (see ops/laplace.hpp), in one place for the gauge, the residual
// and the CPU assembly: pixel i = y * width + x; the edge to the right / lower neighbour has weight
// channel 0 / 1 at i, and exists only when both ends are inside the grid and not outside pixels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "celkit/ops/laplace.hpp"

namespace celkit::ops::detail {

class LaplaceGrid {
public:
    // The problem must outlive the grid and be validated.
    explicit LaplaceGrid(const LaplaceProblem& problem)
        : width_(static_cast<std::size_t>(problem.width())),
          height_(static_cast<std::size_t>(problem.height())),
          kind_(problem.kind.data())
    {
        if (!problem.weights.empty()) {
            right_ = problem.weights.plane(0);
            down_ = problem.weights.plane(1);
        }
    }

    std::size_t size() const { return width_ * height_; }
    PixelKind kind(std::size_t i) const { return static_cast<PixelKind>(kind_[i]); }

    // Calls fn(j, w_ij) for every existing edge of pixel i (w may be 0: a cut edge still exists).
    template <typename Fn>
    void for_each_edge(std::size_t i, Fn&& fn) const
    {
        if (kind(i) == PixelKind::outside) return;
        const std::size_t x = i % width_, y = i / width_;
        if (x > 0 && kind(i - 1) != PixelKind::outside) fn(i - 1, weight(right_, i - 1));
        if (x + 1 < width_ && kind(i + 1) != PixelKind::outside) fn(i + 1, weight(right_, i));
        if (y > 0 && kind(i - width_) != PixelKind::outside) fn(i - width_, weight(down_, i - width_));
        if (y + 1 < height_ && kind(i + width_) != PixelKind::outside) fn(i + width_, weight(down_, i));
    }

    // The weight of the edge between neighbours a and b = a + 1 (same row) or b = a + width (with
    // width 1 both are a + 1: b starts a row then).
    double weight(std::size_t a, std::size_t b) const
    {
        return weight(b == a + 1 && b % width_ != 0 ? right_ : down_, a);
    }

private:
    static double weight(std::span<const float> plane, std::size_t i)
    {
        return plane.empty() ? 1.0 : static_cast<double>(plane[i]);
    }

    std::size_t width_, height_;
    std::span<const std::uint8_t> kind_;
    std::span<const float> right_, down_;
};

}  // namespace celkit::ops::detail
