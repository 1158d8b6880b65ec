// Synthetic line drawings of the registration tests (test_registration*.cpp): anti-aliased strokes
// from signed distances, and the 200x160 test scene with its mask.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"

namespace celkit::test::registration_scenes {

using Ink = std::function<float(float, float)>;  // signed distance to the strokes (negative inside)
using Motion = std::function<ScenePoint(ScenePoint)>;

inline ImageF draw(int w, int h, const Ink& ink)
{
    ImageF img(w, h, 1, 1.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float cover = std::clamp(0.5f - ink(x + 0.5f, y + 0.5f), 0.0f, 1.0f);
            img.at(x, y) = 1.0f - 0.9f * cover;
        }
    return img;
}

inline float ring(float x, float y, float cx, float cy, float r)
{
    return std::abs(std::hypot(x - cx, y - cy) - r) - 1.0f;
}

inline float segment(float x, float y, float ax, float ay, float bx, float by)
{
    const float vx = bx - ax, vy = by - ay;
    const float t = std::clamp(((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy), 0.0f, 1.0f);
    return std::hypot(x - ax - t * vx, y - ay - t * vy) - 1.0f;
}

// Rectangle [x0, x1] x [y0, y1]: its outline and a diagonal cross-hatch (spacing 9 px) inside.
inline float hatched_rect(float x, float y, float x0, float y0, float x1, float y1)
{
    const float dx = std::max(x0 - x, x - x1), dy = std::max(y0 - y, y - y1);
    const float outside = std::hypot(std::max(dx, 0.0f), std::max(dy, 0.0f)) + std::min(std::max(dx, dy), 0.0f);
    float d = std::abs(outside) - 1.0f;
    if (outside < 0.0f) {
        const float g = 9.0f, u = (x + y) / std::sqrt(2.0f), v = (x - y) / std::sqrt(2.0f);
        d = std::min(d, std::min(std::abs(u - g * std::round(u / g)), std::abs(v - g * std::round(v / g))) - 1.0f);
    }
    return d;
}

// The 200x160 test drawing: a ring with a cross, a double ring, a hatched rectangle (3 mask components).
inline float scene_ink(float x, float y)
{
    float d = ring(x, y, 55, 60, 32);
    d = std::min(d, std::min(segment(x, y, 35, 60, 75, 60), segment(x, y, 55, 40, 55, 80)));
    d = std::min(d, std::min(ring(x, y, 145, 45, 22), ring(x, y, 145, 45, 10)));
    d = std::min(d, hatched_rect(x, y, 110, 92, 175, 140));
    return d;
}

inline ImageU8 scene_mask(int w, int h)
{
    ImageU8 m(w, h, 1, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float px = x + 0.5f, py = y + 0.5f;
            const bool in = std::hypot(px - 55, py - 60) < 38 || std::hypot(px - 145, py - 45) < 28 ||
                            (px > 105 && px < 180 && py > 87 && py < 145);
            m.at(x, y) = in ? 1 : 0;
        }
    return m;
}

struct Case {
    ImageF source, target;
    ImageU8 mask;
};

// Target = the source drawing carried by the motion (drawn through its inverse).
inline Case make_case(int w, int h, const Ink& ink, const Motion& inverse, ImageU8 mask)
{
    return {draw(w, h, ink),
            draw(w, h,
                 [&](float x, float y) {
                     const ScenePoint p = inverse({x, y});
                     return ink(p.x, p.y);
                 }),
            std::move(mask)};
}

// The 720x576 (PAL) drawing: a 6 x 5 grid of rings with crosses, growing to the lower right.
inline float grid_ink(float x, float y)
{
    const float cx = 60 + 120 * std::clamp(std::round((x - 60) / 120), 0.0f, 5.0f);
    const float cy = 58 + 115 * std::clamp(std::round((y - 58) / 115), 0.0f, 4.0f);
    const float r = 30 + 0.05f * cx + 0.04f * cy;
    return std::min(ring(x, y, cx, cy, r), std::min(segment(x, y, cx - 20, cy - 5, cx + 15, cy + 10),
                                                    segment(x, y, cx + 3, cy - 22, cx - 4, cy + 18)));
}

inline Motion shift(float dx, float dy)
{
    return [=](ScenePoint p) { return ScenePoint{p.x + dx, p.y + dy}; };
}

// A ring with a cross near the right border of a 200x160 frame, moved by shift(14, 3): its right part
// leaves the frame. The mask is the disc around the ring.
inline Case leaving_frame_case()
{
    const auto ink = [](float x, float y) {
        return std::min(ring(x, y, 172, 80, 18),
                        std::min(segment(x, y, 160, 80, 184, 80), segment(x, y, 172, 68, 172, 92)));
    };
    ImageU8 mask(200, 160, 1, 0);
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 200; ++x) mask.at(x, y) = std::hypot(x + 0.5f - 172, y + 0.5f - 80) < 22 ? 1 : 0;
    return make_case(200, 160, ink, shift(-14, -3), std::move(mask));
}

}  // namespace celkit::test::registration_scenes
