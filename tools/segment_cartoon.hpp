// Deterministic test cartoons with known regions for segmentation (tests/test_segment*.cpp and
// `celkit bench segment`): flat-coloured ellipses and boxes painted in order, each with an anti-aliased
// dark outline of its own width, on a two-tone textured background, plus Gaussian noise. Ground truth:
// the shape whose interior holds each pixel centre, and where any outline ink lies.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "celkit/core/image.hpp"

namespace celkit::sample {

struct CartoonShape {
    bool box = false;      // ellipse otherwise
    float cx, cy, rx, ry;  // in units of the image width and height
    std::array<float, 3> colour;
    float outline_width;      // pixels; 0: none (a fill edge without ink)
    bool background = false;  // filled with the background texture (a hole showing the paper)
};

struct CartoonOptions {
    int width = 320, height = 240;
    unsigned seed = 1;
    float noise = 0.02f;                                // Gaussian, per channel
    std::array<float, 3> paper_a{0.88f, 0.92f, 0.80f};  // the two tones of the background texture
    std::array<float, 3> paper_b{0.66f, 0.78f, 0.56f};
    std::array<float, 3> ink{0.06f, 0.05f, 0.05f};
};

struct CartoonArt {
    ImageF image;     // RGB in [0,1]
    ImageI32 shape;   // 0 background, i + 1 for shape i (topmost whose interior holds the centre)
    ImageU8 outline;  // 1 where any outline ink covers the pixel (excluded from region scores)
    ImageI32 line;    // i + 1 where shape i's own outline covers at least half the pixel, on top; else 0
};

// A character-like layout: body, two eyes of one colour with pupils, a shirt and a ball of one colour,
// a box with a hole showing the textured background; outline widths 1.5 to 4 px.
inline std::vector<CartoonShape> default_cartoon_shapes()
{
    const std::array<float, 3> skin{0.95f, 0.72f, 0.48f}, white{0.97f, 0.97f, 0.97f}, pupil{0.20f, 0.25f, 0.60f},
        red{0.85f, 0.20f, 0.20f}, blue{0.30f, 0.50f, 0.90f};
    return {
        {false, 0.40f, 0.50f, 0.20f, 0.32f, skin, 3.0f},      {false, 0.33f, 0.36f, 0.06f, 0.08f, white, 2.0f},
        {false, 0.47f, 0.36f, 0.06f, 0.08f, white, 1.5f},     {false, 0.34f, 0.38f, 0.022f, 0.03f, pupil, 1.5f},
        {false, 0.46f, 0.38f, 0.022f, 0.03f, pupil, 2.0f},    {true, 0.40f, 0.76f, 0.17f, 0.08f, red, 4.0f},
        {false, 0.78f, 0.25f, 0.09f, 0.12f, red, 2.5f},       {true, 0.78f, 0.70f, 0.11f, 0.15f, blue, 3.0f},
        {false, 0.78f, 0.70f, 0.05f, 0.065f, {}, 2.0f, true},
    };
}

inline CartoonArt make_cartoon(const CartoonOptions& o, const std::vector<CartoonShape>& shapes)
{
    const int w = o.width, h = o.height;
    CartoonArt art{ImageF(w, h, 3), ImageI32(w, h, 1), ImageU8(w, h, 1), ImageI32(w, h, 1)};
    std::mt19937 rng(o.seed);
    std::normal_distribution<float> noise(0.0f, o.noise);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
            // Two tones with soft transitions (blobs of ~10 px): two histogram peaks.
            const float raw = std::sin(px * 0.42f + 2.0f * std::sin(py * 0.26f)) * std::cos(py * 0.34f + 0.5f);
            const float t = std::clamp(raw * 6.0f + 0.5f, 0.0f, 1.0f);
            std::array<float, 3> paper{}, c{};
            for (int k = 0; k < 3; ++k) c[k] = paper[k] = o.paper_a[k] * (1 - t) + o.paper_b[k] * t;
            float ink = 0.0f;  // outline coverage after compositing
            int id = 0, line_id = 0;
            for (std::size_t i = 0; i < shapes.size(); ++i) {
                const CartoonShape& s = shapes[i];
                const float fw = static_cast<float>(w), fh = static_cast<float>(h);
                const float ux = px - s.cx * fw, uy = py - s.cy * fh, rx = s.rx * fw, ry = s.ry * fh;
                float d;  // signed distance to the boundary, negative inside
                if (s.box) {
                    d = std::max(std::abs(ux) - rx, std::abs(uy) - ry);
                } else {
                    const float f = std::hypot(ux / rx, uy / ry);
                    const float g = std::hypot(ux / (rx * rx), uy / (ry * ry)) / std::max(f, 1e-6f);
                    d = (f - 1.0f) / std::max(g, 1e-6f);
                }
                if (d < 0.0f) id = static_cast<int>(i) + 1;
                const float fill = std::clamp(0.5f - d, 0.0f, 1.0f);
                const float line =
                    s.outline_width > 0.0f ? std::clamp(s.outline_width / 2 + 0.5f - std::abs(d), 0.0f, 1.0f) : 0.0f;
                for (int k = 0; k < 3; ++k) {
                    c[k] = c[k] * (1 - fill) + (s.background ? paper[k] : s.colour[k]) * fill;
                    c[k] = c[k] * (1 - line) + o.ink[k] * line;
                }
                ink = ink * (1 - fill);
                ink = ink + (1 - ink) * line;
                if (fill >= 0.5f) line_id = 0;  // the fill covers earlier lines
                if (line >= 0.5f) line_id = static_cast<int>(i) + 1;
            }
            for (int k = 0; k < 3; ++k) art.image.at(x, y, k) = std::clamp(c[k] + noise(rng), 0.0f, 1.0f);
            art.shape.at(x, y) = id;
            art.outline.at(x, y) = ink > 0.0f ? 1 : 0;
            art.line.at(x, y) = line_id;
        }
    return art;
}

}  // namespace celkit::sample
