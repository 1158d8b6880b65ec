// ARAP registration (track/registration.hpp) on synthetic anti-aliased drawings moved by a known motion
// (translation, rotation about a point, a smooth bend): the mean endpoint error of the deformation
// against the analytic motion is <= 1 px on line pixels and <= 2 px on all mask pixels; identity gives
// ~0; pins pull the result; odd sizes, several mask components and regions leaving the frame work.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>

#include "celkit/track/registration.hpp"
#include "registration_scenes.hpp"

namespace celkit::test {
namespace {

using namespace registration_scenes;

using track::RegistrationParams;

// White paper with anti-aliased ink, as in test_lazybrush.cpp: coverage falls off over one pixel.

struct Errors {
    double line = 0, all = 0, max_line = 0;
    std::size_t line_n = 0, all_n = 0;
};

// Mean endpoint errors of the deformation against `motion` over mask pixels (optionally only those whose
// true position satisfies `count`); line pixels: source < 0.5.
Errors endpoint_errors(const track::Registration& reg, const ImageF& source, const ImageU8& mask, const Motion& motion,
                       const std::function<bool(ScenePoint)>& count = nullptr)
{
    Errors e;
    for (int y = 0; y < mask.height(); ++y)
        for (int x = 0; x < mask.width(); ++x) {
            if (!mask.at(x, y)) continue;
            const ScenePoint t = motion({x + 0.5f, y + 0.5f});
            if (count && !count(t)) continue;
            const double err = std::hypot(reg.deformation.at(x, y, 0) - t.x, reg.deformation.at(x, y, 1) - t.y);
            e.all += err, ++e.all_n;
            if (source.at(x, y) < 0.5f) e.line += err, ++e.line_n, e.max_line = std::max(e.max_line, err);
        }
    if (e.all_n) e.all /= double(e.all_n);
    if (e.line_n) e.line /= double(e.line_n);
    return e;
}

track::Registration run(const Case& c, const std::vector<track::RegistrationPin>& pins = {},
                        const RegistrationParams& params = {})
{
    const auto t0 = std::chrono::steady_clock::now();
    track::Registration reg = track::register_frames_cpu(c.source, c.mask, c.target, pins, params);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "  registration " << c.source.width() << "x" << c.source.height() << ", cell " << params.cell << ": "
              << reg.iterations << " iterations, " << reg.lattice.rest.size() << " corners, mean line distance "
              << reg.mean_line_distance() << " px, " << ms << " ms\n";
    return reg;
}

void expect_accurate(const track::Registration& reg, const Case& c, const Motion& motion, double line_limit = 1.0,
                     double all_limit = 2.0)
{
    const Errors e = endpoint_errors(reg, c.source, c.mask, motion);
    std::cout << "  endpoint error: line " << e.line << " px (max " << e.max_line << "), all " << e.all << " px\n";
    ASSERT_GT(e.line_n, 100u);
    EXPECT_LE(e.line, line_limit);
    EXPECT_LE(e.all, all_limit);
}

Motion rotation(float degrees, float cx, float cy)
{
    const float a = degrees * 3.14159265f / 180.0f, co = std::cos(a), si = std::sin(a);
    return [=](ScenePoint p) {
        return ScenePoint{cx + co * (p.x - cx) - si * (p.y - cy), cy + si * (p.x - cx) + co * (p.y - cy)};
    };
}

TEST(Registration, IdentityGivesZeroDisplacement)
{
    const Motion id = [](ScenePoint p) { return p; };
    const Case c = make_case(200, 160, scene_ink, id, scene_mask(200, 160));
    const track::Registration reg = run(c);
    const Errors e = endpoint_errors(reg, c.source, c.mask, id);
    EXPECT_LT(e.all, 0.05);
    EXPECT_LT(e.line, 0.05);
    // NaN exactly outside the mask.
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 200; ++x) ASSERT_EQ(std::isnan(reg.deformation.at(x, y, 0)), c.mask.at(x, y) == 0);
}

TEST(Registration, Translation)
{
    const Case c = make_case(
        200, 160, scene_ink,
        [](ScenePoint p) {
            return ScenePoint{p.x - 7, p.y + 4};
        },
        scene_mask(200, 160));
    expect_accurate(run(c), c, [](ScenePoint p) { return ScenePoint{p.x + 7, p.y - 4}; });
}

TEST(Registration, RotationAboutAPoint)
{
    const Case c = make_case(200, 160, scene_ink, rotation(-5, 100, 80), scene_mask(200, 160));
    expect_accurate(run(c), c, rotation(5, 100, 80));
}

TEST(Registration, SmoothBend)
{
    const Case c = make_case(
        200, 160, scene_ink,
        [](ScenePoint p) {
            return ScenePoint{p.x - 3 * std::sin(p.y / 40), p.y};
        },
        scene_mask(200, 160));
    expect_accurate(run(c), c, [](ScenePoint p) { return ScenePoint{p.x + 3 * std::sin(p.y / 40), p.y}; });
}

TEST(Registration, SizesNotMultiplesOfTheCell)
{
    for (int cell : {12, 16, 20}) {
        SCOPED_TRACE("cell " + std::to_string(cell));
        const Case c = make_case(
            203, 157, scene_ink,
            [](ScenePoint p) {
                return ScenePoint{p.x - 5, p.y - 3};
            },
            scene_mask(203, 157));
        RegistrationParams params;
        params.cell = cell;
        params.initial_radius = float(cell);
        const track::Registration reg = run(c, {}, params);
        EXPECT_EQ(reg.deformation.width(), 203);
        EXPECT_EQ(reg.deformation.height(), 157);
        EXPECT_EQ(reg.deformation.channels(), 2);
        expect_accurate(reg, c, [](ScenePoint p) { return ScenePoint{p.x + 5, p.y + 3}; });
    }
}

TEST(Registration, PinPullsTowardItsTarget)
{
    const Motion id = [](ScenePoint p) { return p; };
    const Case c = make_case(200, 160, scene_ink, id, scene_mask(200, 160));
    const ScenePoint from{60, 66}, to{66, 70};
    const track::Registration free = run(c);
    const track::Registration pinned = run(c, {{from, to}});
    const ScenePoint a = free.lattice.map(from), b = pinned.lattice.map(from);
    const double before = std::hypot(a.x - to.x, a.y - to.y), after = std::hypot(b.x - to.x, b.y - to.y);
    std::cout << "  pin: distance to `to` " << before << " px without, " << after << " px with the pin\n";
    EXPECT_LT(after, 0.25 * before);
    // A pin outside the lattice is ignored.
    const track::Registration outside = run(c, {{{2, 150}, {20, 150}}});
    EXPECT_LT(endpoint_errors(outside, c.source, c.mask, id).all, 0.05);
}

TEST(Registration, RegionLeavingTheFrame)
{
    // One ring with a cross near the right border moves 14 px right: its right part leaves the frame.
    const Case c = leaving_frame_case();
    const ImageU8& mask = c.mask;
    const Motion motion = shift(14, 3);
    const track::Registration reg = run(c);
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 200; ++x)
            if (mask.at(x, y)) {
                ASSERT_TRUE(std::isfinite(reg.deformation.at(x, y, 0)));
            }
    double max_x = 0;
    for (const ScenePoint& p : reg.lattice.position) max_x = std::max(max_x, double(p.x));
    EXPECT_GT(max_x, 200.0);  // corners outside the target are allowed
    const Errors e = endpoint_errors(reg, c.source, mask, motion, [](ScenePoint t) { return t.x < 198; });
    std::cout << "  in-frame endpoint error: line " << e.line << " px, all " << e.all << " px\n";
    EXPECT_LE(e.line, 1.0);
    EXPECT_LE(e.all, 2.0);
}

TEST(Registration, RejectsBadInput)
{
    const ImageF img(40, 30, 1, 1.0f);
    const ImageU8 mask(40, 30, 1, 1);
    EXPECT_THROW(track::register_frames_cpu(img, ImageU8(40, 30, 1, 0), img, {}, {}), InvalidArgument);
    EXPECT_THROW(track::register_frames_cpu(img, ImageU8(41, 30, 1, 1), img, {}, {}), InvalidArgument);
    EXPECT_THROW(track::register_frames_cpu(ImageF(40, 30, 3, 1.0f), mask, img, {}, {}), InvalidArgument);
    RegistrationParams bad;
    bad.cell = 1;
    EXPECT_THROW(track::register_frames_cpu(img, mask, img, {}, bad), InvalidArgument);
    // No lines at all: identity, no crash.
    const track::Registration reg = track::register_frames_cpu(img, mask, img, {}, {});
    EXPECT_FLOAT_EQ(reg.deformation.at(10, 10, 0), 10.5f);
    EXPECT_FLOAT_EQ(reg.deformation.at(10, 10, 1), 10.5f);
}

// 720x576 (PAL) with a grid of rings and crosses, bent; whole frame as the mask. Prints the time.
TEST(Registration, FullFrameBend)
{
    const Case c = make_case(
        720, 576, grid_ink,
        [](ScenePoint p) {
            return ScenePoint{p.x - 3 * std::sin(p.y / 40), p.y};
        },
        ImageU8(720, 576, 1, 1));
    const auto t0 = std::chrono::steady_clock::now();
    const track::Registration reg = run(c);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Errors e = endpoint_errors(reg, c.source, c.mask, [](ScenePoint p) {
        return ScenePoint{p.x + 3 * std::sin(p.y / 40), p.y};
    });
    std::cout << "  720x576 endpoint error: line " << e.line << " px, all " << e.all << " px, " << s << " s\n";
    EXPECT_LE(e.line, 1.0);
    EXPECT_LE(e.all, 2.0);
    EXPECT_LT(s, 20.0);  // a sanity bound for slow (sanitizer) builds; release: well under a second
}

}  // namespace
}  // namespace celkit::test
