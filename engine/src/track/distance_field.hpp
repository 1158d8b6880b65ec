// The clamped distance field of the target's lines as both registration paths read it on the CPU
// (registration_cpu.cpp matches on it; registration_gpu.cpp uploads it and evaluates the final energy).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace celkit::track::detail {

// Target distance field, clamped; reads outside the target give `outside`.
struct DistanceField {
    int w = 0, h = 0;
    float outside = 0.0f;
    std::vector<float> d;

    float nearest(int x, int y) const
    {
        if (x < 0 || y < 0 || x >= w || y >= h) return outside;
        return d[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
    }
    // Bilinear between pixel centres at the continuous point p.
    float bilinear(float px, float py) const
    {
        const float sx = px - 0.5f, sy = py - 0.5f;
        const float fx = std::floor(sx), fy = std::floor(sy);
        const int x = static_cast<int>(fx), y = static_cast<int>(fy);
        const float u = sx - fx, v = sy - fy;
        const float a = nearest(x, y), b = nearest(x + 1, y), c = nearest(x, y + 1), e = nearest(x + 1, y + 1);
        return (1 - v) * ((1 - u) * a + u * b) + v * ((1 - u) * c + u * e);
    }
};

}  // namespace celkit::track::detail
