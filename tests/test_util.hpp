// Helpers shared by the filter tests: deterministic test images and a tolerance comparison.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "celkit/core/image.hpp"

namespace celkit::test {

// Smooth structure (blobs, a dark line) plus uniform noise, values in [0,1], deterministic per seed.
inline ImageF test_image(int w, int h, int channels, unsigned seed = 1)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> noise(-0.1f, 0.1f);
    ImageF img(w, h, channels);
    for (int c = 0; c < channels; ++c)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float fx = static_cast<float>(x) / static_cast<float>(std::max(1, w));
                const float fy = static_cast<float>(y) / static_cast<float>(std::max(1, h));
                float v = 0.6f + 0.3f * std::sin(6.0f * fx + static_cast<float>(c)) * std::cos(4.0f * fy);
                if (std::abs(x - w / 3) < 2) v = 0.05f;  // a dark outline
                img.at(x, y, c) = std::clamp(v + noise(rng), 0.0f, 1.0f);
            }
    return img;
}

// Passes when |a - b| <= abs_tol + rel_tol * |b| for every sample; reports the worst sample.
inline ::testing::AssertionResult images_near(const ImageF& a, const ImageF& b, float abs_tol, float rel_tol)
{
    if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels())
        return ::testing::AssertionFailure() << "shapes differ";
    float worst = 0.0f;
    std::size_t worst_i = 0;
    for (std::size_t i = 0; i < a.data().size(); ++i) {
        const float excess = std::abs(a.data()[i] - b.data()[i]) - (abs_tol + rel_tol * std::abs(b.data()[i]));
        if (!(excess <= worst) || std::isnan(a.data()[i])) {
            worst = std::isnan(a.data()[i]) ? INFINITY : excess;
            worst_i = i;
        }
    }
    if (worst > 0.0f)
        return ::testing::AssertionFailure() << "sample " << worst_i << ": " << a.data()[worst_i] << " vs "
                                             << b.data()[worst_i] << " (abs " << abs_tol << " + rel " << rel_tol << ")";
    return ::testing::AssertionSuccess();
}

}  // namespace celkit::test
