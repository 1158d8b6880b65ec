// Textures, coordinate maps and an independent bilinear filter for the texture sampling tests
// (test_texture_sample.cpp, test_texture_sample_conformance.cpp).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

#include "celkit/core/image.hpp"
#include "celkit/ops/texture_sample.hpp"

namespace celkit::test {

// Random RGBA texels, deterministic per seed.
inline ImageF random_texture(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    ImageF t(w, h, 4);
    for (float& v : t.data()) v = u(rng);
    return t;
}

// Smooth structure plus a little noise: what a cartoon texture looks like, and what trilinear
// filtering at 8 bits handles without large steps between levels.
inline ImageF smooth_texture(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> noise(-0.08f, 0.08f);
    ImageF t(w, h, 4);
    for (int c = 0; c < 4; ++c)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float fx = 2 * std::numbers::pi_v<float> * x / w, fy = 2 * std::numbers::pi_v<float> * y / h;
                t.at(x, y, c) =
                    std::clamp(0.5f + 0.35f * std::sin(2 * fx + c) * std::cos(3 * fy) + noise(rng), 0.0f, 1.0f);
            }
    return t;
}

inline ImageF centre_coords(int w, int h, float scale = 1.0f)
{
    ImageF c(w, h, 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            c.at(x, y, 0) = scale * (x + 0.5f);
            c.at(x, y, 1) = scale * (y + 0.5f);
        }
    return c;
}

inline std::array<float, 4> texel(const ImageF& level, int x, int y)
{
    const int w = level.width(), h = level.height();
    x = ((x % w) + w) % w;
    y = ((y % h) + h) % h;
    return {level.at(x, y, 0), level.at(x, y, 1), level.at(x, y, 2), level.at(x, y, 3)};
}

// Independent bilinear: the sum over every texel (and its periodic copies next to the period the
// point is in) of the texel times the tent weight max(0, 1 - |u - centre|) per axis, in level-k texels.
inline std::array<float, 4> brute_bilinear(const ImageF& level, double u, double v)
{
    std::array<double, 4> acc{};
    const int w = level.width(), h = level.height();
    u -= w * std::floor(u / w);
    v -= h * std::floor(v / h);
    for (int y = -h; y < 2 * h; ++y)
        for (int x = -w; x < 2 * w; ++x) {
            const double wx = std::max(0.0, 1.0 - std::abs(u - (x + 0.5))),
                         wy = std::max(0.0, 1.0 - std::abs(v - (y + 0.5)));
            if (wx * wy == 0.0) continue;
            const auto t = texel(level, x, y);
            for (int c = 0; c < 4; ++c) acc[c] += wx * wy * t[c];
        }
    return {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};
}

inline void expect_rgba_near(const std::array<float, 4>& a, const std::array<float, 4>& b, float tol, const std::string& what)
{
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], tol) << what << " channel " << c;
}

}  // namespace celkit::test
