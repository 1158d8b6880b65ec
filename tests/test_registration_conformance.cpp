// ARAP registration on the GPU (register_frames_gpu, track/registration.hpp) against the CPU reference,
// validation layer on, on the synthetic drawings of test_registration.cpp (the drawing helpers are
// repeated here: that file keeps them private): lattice corner positions within 0.25 px (max) and
// 0.05 px (mean) of the CPU's, and the GPU result's own endpoint error against the analytic motion
// within the CPU test's bounds (<= 1 px on line pixels, <= 2 px on all mask pixels). Also the Exec
// dispatcher, the GPU path's limits, tiny images, and the 720x576 timing of both paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>

#include "celkit/track/registration.hpp"
#include "registration_scenes.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

using namespace registration_scenes;

using track::RegistrationParams;

// Corner tolerances GPU vs CPU, px (measured on lavapipe: see the report printed by each test).
constexpr double kMaxCornerError = 0.25;
constexpr double kMeanCornerError = 0.05;

struct Errors {
    double line = 0, all = 0;
    std::size_t line_n = 0;
};

Errors endpoint_errors(const track::Registration& reg, const Case& c, const Motion& motion,
                       const std::function<bool(ScenePoint)>& count = nullptr)
{
    Errors e;
    std::size_t all_n = 0;
    for (int y = 0; y < c.mask.height(); ++y)
        for (int x = 0; x < c.mask.width(); ++x) {
            if (!c.mask.at(x, y)) continue;
            const ScenePoint t = motion({x + 0.5f, y + 0.5f});
            if (count && !count(t)) continue;
            const double err = std::hypot(reg.deformation.at(x, y, 0) - t.x, reg.deformation.at(x, y, 1) - t.y);
            e.all += err, ++all_n;
            if (c.source.at(x, y) < 0.5f) e.line += err, ++e.line_n;
        }
    if (all_n) e.all /= double(all_n);
    if (e.line_n) e.line /= double(e.line_n);
    return e;
}

Motion rotation(float degrees, float cx, float cy)
{
    const float a = degrees * 3.14159265f / 180.0f, co = std::cos(a), si = std::sin(a);
    return [=](ScenePoint p) {
        return ScenePoint{cx + co * (p.x - cx) - si * (p.y - cy), cy + si * (p.x - cx) + co * (p.y - cy)};
    };
}

Motion bend(float sign)
{
    return [=](ScenePoint p) { return ScenePoint{p.x + sign * 3 * std::sin(p.y / 40), p.y}; };
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class RegistrationConformance : public GpuTest {
protected:
    struct Pair {
        track::Registration cpu, gpu;
        double cpu_s = 0, gpu_s = 0;
    };

    // Both paths on one case; the GPU corners must be within the tolerances of the CPU's, the
    // deformations NaN at the same pixels and the bookkeeping equal.
    Pair run_both(const Case& c, const std::vector<track::RegistrationPin>& pins = {},
                  const RegistrationParams& params = {}, std::vector<gpu::PassTime>* times = nullptr)
    {
        Pair p;
        auto t0 = std::chrono::steady_clock::now();
        p.cpu = track::register_frames_cpu(c.source, c.mask, c.target, pins, params);
        p.cpu_s = seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        p.gpu = track::register_frames_gpu(c.source, c.mask, c.target, pins, params, context(), times);
        p.gpu_s = seconds_since(t0);
        EXPECT_EQ(p.gpu.lattice.rest.size(), p.cpu.lattice.rest.size());
        EXPECT_EQ(p.gpu.line_pixels, p.cpu.line_pixels);
        double max_err = 0, sum = 0;
        for (std::size_t k = 0; k < p.cpu.lattice.position.size(); ++k) {
            const ScenePoint a = p.cpu.lattice.position[k], b = p.gpu.lattice.position[k];
            const double e = std::hypot(double(a.x) - b.x, double(a.y) - b.y);
            max_err = std::max(max_err, e), sum += e;
        }
        const double mean = sum / double(std::max<std::size_t>(p.cpu.lattice.position.size(), 1));
        std::cout << "  " << c.source.width() << "x" << c.source.height() << ", cell " << params.cell << ": "
                  << p.cpu.lattice.rest.size() << " corners, iterations cpu " << p.cpu.iterations << " gpu "
                  << p.gpu.iterations << "; GPU-CPU corners max " << max_err << " px, mean " << mean
                  << " px; mean line distance cpu " << p.cpu.mean_line_distance() << " gpu "
                  << p.gpu.mean_line_distance() << "; " << p.cpu_s * 1e3 << " ms cpu, " << p.gpu_s * 1e3 << " ms gpu\n";
        EXPECT_LE(max_err, kMaxCornerError);
        EXPECT_LE(mean, kMeanCornerError);
        EXPECT_EQ(p.gpu.deformation.width(), c.source.width());
        EXPECT_EQ(p.gpu.deformation.height(), c.source.height());
        EXPECT_EQ(p.gpu.deformation.channels(), 2);
        int nan_mismatch = 0;
        for (int y = 0; y < c.mask.height(); ++y)
            for (int x = 0; x < c.mask.width(); ++x)
                nan_mismatch += std::isnan(p.gpu.deformation.at(x, y, 0)) != (c.mask.at(x, y) == 0) ? 1 : 0;
        EXPECT_EQ(nan_mismatch, 0);
        return p;
    }

    static void expect_accurate(const track::Registration& reg, const Case& c, const Motion& motion)
    {
        const Errors e = endpoint_errors(reg, c, motion);
        std::cout << "  GPU endpoint error: line " << e.line << " px, all " << e.all << " px\n";
        ASSERT_GT(e.line_n, 100u);
        EXPECT_LE(e.line, 1.0);
        EXPECT_LE(e.all, 2.0);
    }
};

TEST_F(RegistrationConformance, Identity)
{
    const Motion id = [](ScenePoint p) { return p; };
    const Case c = make_case(200, 160, scene_ink, id, scene_mask(200, 160));
    const Pair p = run_both(c);
    const Errors e = endpoint_errors(p.gpu, c, id);
    EXPECT_LT(e.all, 0.05);
    EXPECT_LT(e.line, 0.05);
}

TEST_F(RegistrationConformance, Translation)
{
    const Case c = make_case(200, 160, scene_ink, shift(-7, 4), scene_mask(200, 160));
    expect_accurate(run_both(c).gpu, c, shift(7, -4));
}

TEST_F(RegistrationConformance, RotationAboutAPoint)
{
    const Case c = make_case(200, 160, scene_ink, rotation(-5, 100, 80), scene_mask(200, 160));
    expect_accurate(run_both(c).gpu, c, rotation(5, 100, 80));
}

TEST_F(RegistrationConformance, SmoothBend)
{
    const Case c = make_case(200, 160, scene_ink, bend(-1), scene_mask(200, 160));
    expect_accurate(run_both(c).gpu, c, bend(1));
}

TEST_F(RegistrationConformance, SizesNotMultiplesOfTheCell)
{
    for (int cell : {12, 16, 20}) {
        SCOPED_TRACE("cell " + std::to_string(cell));
        const Case c = make_case(203, 157, scene_ink, shift(-5, -3), scene_mask(203, 157));
        RegistrationParams params;
        params.cell = cell;
        params.initial_radius = float(cell);
        expect_accurate(run_both(c, {}, params).gpu, c, shift(5, 3));
    }
}

TEST_F(RegistrationConformance, Pins)
{
    const Motion id = [](ScenePoint p) { return p; };
    const Case c = make_case(200, 160, scene_ink, id, scene_mask(200, 160));
    const ScenePoint from{60, 66}, to{66, 70};
    // Two pins on one cell, one on another, one outside the lattice (ignored).
    const Pair p = run_both(c, {{from, to}, {{58, 70}, {63, 73}}, {{140, 40}, {141, 42}}, {{2, 150}, {20, 150}}});
    const ScenePoint b = p.gpu.lattice.map(from);
    const track::Registration free = track::register_frames_gpu(c.source, c.mask, c.target, {}, {}, context());
    const ScenePoint a = free.lattice.map(from);
    const double before = std::hypot(a.x - to.x, a.y - to.y), after = std::hypot(b.x - to.x, b.y - to.y);
    std::cout << "  pin: distance to `to` " << before << " px without, " << after << " px with the pins\n";
    EXPECT_LT(after, 0.25 * before);
}

TEST_F(RegistrationConformance, RegionLeavingTheFrame)
{
    const Case c = leaving_frame_case();
    const Pair p = run_both(c);
    const Errors e = endpoint_errors(p.gpu, c, shift(14, 3), [](ScenePoint t) { return t.x < 198; });
    std::cout << "  GPU in-frame endpoint error: line " << e.line << " px, all " << e.all << " px\n";
    EXPECT_LE(e.line, 1.0);
    EXPECT_LE(e.all, 2.0);
}

TEST_F(RegistrationConformance, TinyImagesAndNoLines)
{
    // 1x1 and 17x5 without lines: identity.
    for (const auto& [w, h] : {std::pair{1, 1}, std::pair{17, 5}}) {
        const ImageF blank(w, h, 1, 1.0f);
        const track::Registration reg =
            track::register_frames_gpu(blank, ImageU8(w, h, 1, 1), blank, {}, {}, context());
        EXPECT_FLOAT_EQ(reg.deformation.at(w - 1, h - 1, 0), float(w) - 0.5f);
        EXPECT_FLOAT_EQ(reg.deformation.at(w - 1, h - 1, 1), float(h) - 0.5f);
    }
    // 33x21, cell 4: a shifted cross; the target a different size.
    const auto ink = [](float x, float y) {
        return std::min(segment(x, y, 5, 10, 27, 11), segment(x, y, 16, 3, 15, 18));
    };
    Case c{draw(33, 21, ink), draw(35, 22, [&](float x, float y) { return ink(x - 1, y - 1); }), ImageU8(33, 21, 1, 1)};
    RegistrationParams params;
    params.cell = 4;
    params.initial_radius = 4;
    run_both(c, {}, params);
}

TEST_F(RegistrationConformance, DispatcherAndLimits)
{
    const Case c = make_case(200, 160, scene_ink, shift(-3, 2), scene_mask(200, 160));
    std::vector<gpu::PassTime> times;
    const track::Registration g =
        track::register_frames(c.source, c.mask, c.target, {}, {}, ops::Exec::gpu(context(), &times));
    const track::Registration direct = track::register_frames_gpu(c.source, c.mask, c.target, {}, {}, context());
    ASSERT_EQ(g.lattice.position.size(), direct.lattice.position.size());
    for (std::size_t k = 0; k < g.lattice.position.size(); ++k) {  // deterministic
        EXPECT_EQ(g.lattice.position[k].x, direct.lattice.position[k].x);
        EXPECT_EQ(g.lattice.position[k].y, direct.lattice.position[k].y);
    }
    EXPECT_FALSE(times.empty());
    const track::Registration cpu = track::register_frames(c.source, c.mask, c.target, {}, {}, ops::Exec::cpu());
    const track::Registration ref = track::register_frames_cpu(c.source, c.mask, c.target, {}, {});
    for (std::size_t k = 0; k < cpu.lattice.position.size(); ++k)
        EXPECT_EQ(cpu.lattice.position[k].x, ref.lattice.position[k].x);
    RegistrationParams wide;
    wide.initial_radius = float(track::kRegistrationGpuMaxRadius + 1);
    EXPECT_THROW(track::register_frames_gpu(c.source, c.mask, c.target, {}, wide, context()), InvalidArgument);
    RegistrationParams big;
    big.cell = 40;  // 1600 px per cell: an all-ink cell exceeds kRegistrationGpuMaxCellPixels
    const ImageF ink(80, 80, 1, 0.0f);
    EXPECT_THROW(track::register_frames_gpu(ink, ImageU8(80, 80, 1, 1), ink, {}, big, context()), InvalidArgument);
    EXPECT_THROW(track::register_frames_gpu(c.source, ImageU8(200, 160, 1, 0), c.target, {}, {}, context()),
                 InvalidArgument);
    ops::Exec no_context;
    no_context.backend = ops::Backend::gpu;
    EXPECT_THROW(track::register_frames(c.source, c.mask, c.target, {}, {}, no_context), InvalidArgument);
}

// 720x576 (PAL), grid of rings and crosses, bent, whole frame as the mask: both paths timed.
TEST_F(RegistrationConformance, FullFrameBendTiming)
{
    const Case c = make_case(720, 576, grid_ink, bend(-1), ImageU8(720, 576, 1, 1));
    // Warm up (pipeline creation), then time.
    track::register_frames_gpu(c.source, c.mask, c.target, {}, {}, context());
    std::vector<gpu::PassTime> times;
    const Pair p = run_both(c, {}, {}, &times);
    std::map<std::string, std::pair<double, int>> per_pass;
    for (const gpu::PassTime& t : times) per_pass[t.name].first += t.gpu_ms, ++per_pass[t.name].second;
    std::cout << "  720x576 bend: CPU " << p.cpu_s * 1e3 << " ms, GPU " << p.gpu_s * 1e3 << " ms ("
              << context().caps().name << ")\n";
    for (const auto& [name, t] : per_pass)
        std::cout << "    " << name << ": " << t.second << " passes, " << t.first << " ms\n";
    expect_accurate(p.gpu, c, bend(1));
}

}  // namespace
}  // namespace celkit::test
