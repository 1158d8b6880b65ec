// Composition (compose/*.hpp) of fragments of the generated cartoon (tools/segment_cartoon.hpp, no
// noise), measured on the fragments' coverage (ComposeResult::alpha): its area, centroid and spread.
// Identical scribbles leave a fragment in place; a translated target translates it; a scaled target
// scales it uniformly with the uniform warp and only along the scribble with the plain warp; a bent
// target bends it; mirror, flip and rotations are exact pixel permutations or moment swaps; later
// fragments lie on top; CPU and GPU agree; bad compositions are refused naming the JSON path.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "celkit/compose/composition.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/segment/extract.hpp"
#include "cli_test_util.hpp"
#include "gpu_test.hpp"
#include "compose_test_util.hpp"
#include "segment_test_util.hpp"
#include "test_vector_util.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;
using compose::Composition;
using compose::FragmentSpec;
using compose::Mode;

compose::ComposeResult compose_one(const FragmentSpec& f, const ops::Exec& exec = ops::Exec::cpu())
{
    Composition c;
    c.width = 320;
    c.height = 240;
    c.fragments = {f};
    return compose::render_composition(c, {}, {}, exec);
}

struct Moments {
    double area = 0, cx = 0, cy = 0, sx = 0, sy = 0;  // sum of alpha, centroid, standard deviations
};

Moments moments(const ImageF& alpha)
{
    Moments m;
    double sxx = 0, syy = 0;
    for (int y = 0; y < alpha.height(); ++y)
        for (int x = 0; x < alpha.width(); ++x) {
            const double a = alpha.at(x, y), px = x + 0.5, py = y + 0.5;
            m.area += a, m.cx += a * px, m.cy += a * py, sxx += a * px * px, syy += a * py * py;
        }
    m.cx /= m.area, m.cy /= m.area;
    m.sx = std::sqrt(sxx / m.area - m.cx * m.cx);
    m.sy = std::sqrt(syy / m.area - m.cy * m.cy);
    return m;
}

TEST(Compose, IdenticalScribblesLeaveTheFragmentInPlace)
{
    const compose::ComposeResult r = compose_one(shirt(Mode::uniform));
    ASSERT_EQ(r.fragments.size(), 1u);
    // The reference: the extracted fragment itself (celkit extract at input size) over white.
    const ImageF in = io::read_image(source_file()).pixels;
    const segment::Segmentation seg = segment::segment(in, {}, ops::Exec::cpu());
    const segment::Fragment f = segment::extract_fragment(seg, r.fragments[0].regions, ops::Exec::cpu());
    const ImageF frag = segment::fragment_image(in, seg, f, 1);
    double alpha_diff = 0, area = 0, colour_diff = 0;
    int both = 0, either = 0, inside = 0;
    for (int y = 0; y < in.height(); ++y)
        for (int x = 0; x < in.width(); ++x) {
            const float a = frag.at(x, y, 3), b = r.alpha.at(x, y);
            alpha_diff += std::abs(a - b), area += a;
            both += a >= 0.5f && b >= 0.5f, either += a >= 0.5f || b >= 0.5f;
            if (a == 1.0f) {
                for (int k = 0; k < 3; ++k) colour_diff += std::abs(r.image.at(x, y, k) - frag.at(x, y, k)) / 3;
                ++inside;
            }
        }
    EXPECT_LT(alpha_diff / area, 0.02);
    EXPECT_GE(double(both) / either, 0.99);
    EXPECT_LT(colour_diff / inside, 0.01);  // bilinear 4x colours vs the input pixels
    // The rigid identity is the same map.
    const compose::ComposeResult rigid = compose_one(shirt(Mode::rigid));
    for (std::size_t i = 0; i < r.image.data().size(); ++i) ASSERT_NEAR(rigid.image.data()[i], r.image.data()[i], 1e-3f);
}

TEST(Compose, TranslatedTargetTranslatesTheFragment)
{
    const Moments m0 = moments(compose_one(shirt(Mode::uniform)).alpha);
    FragmentSpec f = shirt(Mode::uniform);
    f.scribble_target = {{120.0f, 157.0f}, {216.0f, 157.0f}};  // + (40, -25)
    const ImageF moved = compose_one(f).alpha;
    const Moments m1 = moments(moved);
    EXPECT_NEAR(m1.area, m0.area, 0.01 * m0.area);
    EXPECT_NEAR(m1.cx - m0.cx, 40.0, 0.1);
    EXPECT_NEAR(m1.cy - m0.cy, -25.0, 0.1);
    const ImageF still = compose_one(shirt(Mode::uniform)).alpha;
    int both = 0, either = 0;
    for (int y = 0; y + 25 < 240; ++y)
        for (int x = 0; x + 40 < 320; ++x) {
            const bool a = still.at(x, y + 25) >= 0.5f, b = moved.at(x + 40, y) >= 0.5f;
            both += a && b, either += a || b;
        }
    EXPECT_GE(double(both) / either, 0.98);
}

TEST(Compose, UniformWarpScalesUniformlyAndPlainWarpAlongTheScribble)
{
    const Moments m0 = moments(compose_one(shirt(Mode::uniform)).alpha);
    const float s = 0.6f;
    for (const Mode mode : {Mode::uniform, Mode::warp}) {
        FragmentSpec f = shirt(mode);
        f.scribble_target = {{80.0f, 182.0f}, {80.0f + s * 96.0f, 182.0f}};  // scaled by s about its start
        const Moments m = moments(compose_one(f).alpha);
        if (mode == Mode::uniform) {
            EXPECT_NEAR(m.area / m0.area, s * s, 0.05 * s * s);
            EXPECT_NEAR((m.sx / m.sy) / (m0.sx / m0.sy), 1.0, 0.03);  // aspect ratio kept
        } else {
            EXPECT_NEAR(m.sx / m0.sx, s, 0.03 * s);  // along the scribble
            EXPECT_NEAR(m.sy / m0.sy, 1.0, 0.03);    // across it: unchanged
            EXPECT_NEAR(m.area / m0.area, s, 0.05 * s);
        }
    }
}

TEST(Compose, BentTargetBendsTheFragmentAlongIt)
{
    FragmentSpec f = shirt(Mode::warp);
    // A circular arc through (80, 182) and (176, 182), 24 px higher in the middle.
    const double half = 48.0, sag = 24.0, radius = (half * half + sag * sag) / (2 * sag);
    const double cy = 182.0 - sag + radius, phi = std::asin(half / radius);
    f.scribble_target.clear();
    for (int k = 0; k <= 32; ++k) {
        const double t = -phi + 2 * phi * k / 32.0;
        f.scribble_target.push_back({float(128.0 + radius * std::sin(t)), float(cy - radius * std::cos(t))});
    }
    const compose::ComposeResult r = compose_one(f);
    EXPECT_GT(r.fragments[0].warp.pairs.size(), 2u) << "the straight source was not subdivided along the arc";
    // Per column over the middle 80 % of the arc: the band's centre (between its first and last pixel
    // with alpha >= 0.5) keeps one offset from the arc, while the arc itself drops 14 px there. (Beier-
    // Neely blends the rotated frames of neighbouring chords, which widens the convex side: the offset
    // is about -5 px, the band 46 px thick instead of 42.)
    double lo = 1e9, hi = -1e9, arc_lo = 1e9, arc_hi = -1e9;
    for (int x = 90; x <= 166; ++x) {
        int top = -1, bottom = -1;
        for (int y = 0; y < 240; ++y)
            if (r.alpha.at(x, y) >= 0.5f) {
                if (top < 0) top = y;
                bottom = y;
            }
        ASSERT_GE(top, 0) << "column " << x << " is empty";
        const double rise = std::sqrt(radius * radius - (x + 0.5 - 128.0) * (x + 0.5 - 128.0));
        const double arc = cy - rise, offset = 0.5 * (top + bottom + 1) - arc;
        lo = std::min(lo, offset), hi = std::max(hi, offset);
        arc_lo = std::min(arc_lo, arc), arc_hi = std::max(arc_hi, arc);
        // Across the band (the column's extent times the cosine of the arc's slope): about the shirt's.
        EXPECT_NEAR((bottom + 1 - top) * rise / radius, 42.4, 6.0) << "thickness at column " << x;
    }
    EXPECT_GT(arc_hi - arc_lo, 12.0);
    EXPECT_LT(hi - lo, 4.0);
    EXPECT_LT(std::abs(0.5 * (hi + lo)), 8.0);
}

TEST(Compose, RigidToolsAreExact)
{
    const compose::ComposeResult id = compose_one(shirt(Mode::rigid));
    const auto& b = id.fragments[0].bounds;
    const int sum_x = int(b[0] + b[2]), sum_y = int(b[1] + b[3]);  // 2 x the centre
    FragmentSpec f = shirt(Mode::rigid);
    f.transform.mirror = true;
    const ImageF mirrored = compose_one(f).image;
    f.transform = {};
    f.transform.flip = true;
    const ImageF flipped = compose_one(f).image;
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x) {
            const int mx = sum_x - 1 - x, fy = sum_y - 1 - y;
            for (int k = 0; k < 3; ++k) {
                if (mx >= 0 && mx < 320) {
                    ASSERT_NEAR(mirrored.at(x, y, k), id.image.at(mx, y, k), 1e-5f) << x << "," << y;
                }
                if (fy >= 0 && fy < 240) {
                    ASSERT_NEAR(flipped.at(x, y, k), id.image.at(x, fy, k), 1e-5f) << x << "," << y;
                }
            }
        }
    f.transform = {};
    f.transform.flip = f.transform.mirror = true;
    const ImageF both = compose_one(f).image;
    f.transform = {};
    f.transform.rotate = 180.0f;
    const ImageF half_turn = compose_one(f).image;
    for (std::size_t i = 0; i < both.data().size(); ++i) ASSERT_NEAR(half_turn.data()[i], both.data()[i], 1e-4f);

    const Moments m0 = moments(id.alpha);
    f.transform = {};
    f.transform.rotate = 90.0f;
    f.transform.translate = {10.0f, -30.0f};
    const Moments r = moments(compose_one(f).alpha);
    EXPECT_NEAR(r.area, m0.area, 0.01 * m0.area);
    EXPECT_NEAR(r.sx, m0.sy, 0.02 * m0.sy);
    EXPECT_NEAR(r.sy, m0.sx, 0.02 * m0.sx);
    // The centroid turns a quarter clockwise on screen (y down: (dx, dy) -> (-dy, dx)) about the
    // bounding-box centre, then moves by the translation.
    const double ccx = 0.5 * sum_x, ccy = 0.5 * sum_y;
    EXPECT_NEAR(r.cx, ccx - (m0.cy - ccy) + 10.0, 0.3);
    EXPECT_NEAR(r.cy, ccy + (m0.cx - ccx) - 30.0, 0.3);
    f.transform = {};
    f.transform.scale = 0.5f;
    EXPECT_NEAR(moments(compose_one(f).alpha).area / m0.area, 0.25, 0.0125);
}

TEST(Compose, LaterFragmentsLieOnTop)
{
    FragmentSpec body;
    body.source = source_file();
    body.select.points = {{128.0f, 150.0f}};
    body.mode = Mode::rigid;
    FragmentSpec ball = body;
    ball.select.points = {{250.0f, 60.0f}};
    ball.transform.translate = {128.0f - 250.0f, 120.0f - 60.0f};  // onto the body
    Composition c;
    c.width = 320, c.height = 240;
    c.fragments = {body, ball};
    const ImageF ball_on_top = compose::render_composition(c, {}, {}, ops::Exec::cpu()).image;
    c.fragments = {ball, body};
    const ImageF body_on_top = compose::render_composition(c, {}, {}, ops::Exec::cpu()).image;
    // The ball is red (0.85, 0.2, 0.2), the body skin (0.95, 0.72, 0.48).
    EXPECT_NEAR(ball_on_top.at(128, 120, 1), 0.2f, 0.02f);
    EXPECT_NEAR(body_on_top.at(128, 120, 1), 0.72f, 0.02f);
}

TEST(Compose, SvgDrawsWhatTheRasterShows)
{
    const Composition c = bent_and_turned(320, 240, 1.0f, true);
    compose::ComposeParams params;
    params.svg = true;
    const compose::ComposeResult r = compose::render_composition(c, {}, params, ops::Exec::cpu());
    EXPECT_EQ(xml_error(r.svg), "");
    EXPECT_NE(r.svg.find("<g id=\"fragment-2\">"), std::string::npos);
    // The warped curves, rasterized, cover what the warped raster covers.
    const vector::Raster back = vector::rasterize(read_svg_paths(r.svg), 320, 240, {});
    int both = 0, either = 0;
    double colour = 0;
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x) {
            const bool a = r.alpha.at(x, y) >= 0.5f, b = back.coverage.at(x, y) >= 0.5f;
            both += a && b, either += a || b;
            if (r.alpha.at(x, y) == 1.0f && back.coverage.at(x, y) == 1.0f)
                for (int k = 0; k < 3; ++k) colour += std::abs(back.colour.at(x, y, k) - r.image.at(x, y, k)) / 3;
        }
    EXPECT_GE(double(both) / either, 0.95);
    EXPECT_LT(colour / both, 0.05);
}

class ComposeConformance : public GpuTest {};

TEST_F(ComposeConformance, GpuComposesTheCpuPicture)
{
    const Composition c = bent_and_turned(301, 223, 1.3f, false);  // no multiple of the 8 x 8 workgroup
    const compose::ComposeResult cpu = compose::render_composition(c, {}, {}, ops::Exec::cpu());
    const compose::ComposeResult gpu = compose::render_composition(c, {}, {}, ops::Exec::gpu(context()));
    ASSERT_EQ(gpu.fragments.size(), 2u);
    EXPECT_EQ(gpu.fragments[0].regions, cpu.fragments[0].regions);
    double sum = 0;
    int large = 0;
    for (std::size_t i = 0; i < cpu.image.data().size(); ++i) {
        const float d = std::abs(cpu.image.data()[i] - gpu.image.data()[i]);
        sum += d, large += d > 0.02f;
    }
    // The GPU segmentation may move a few outline sub-pixels (test_segment_conformance); the morph pass
    // itself agrees to 1e-4 (test_morph).
    EXPECT_LT(sum / cpu.image.data().size(), 1e-3);
    EXPECT_LE(large, int(cpu.image.data().size() / 500));
}

TEST(Compose, RefusesPlacementsFarOutsideTheSourceOrTheCanvas)
{
    const auto refusal = [](const FragmentSpec& f) {
        try {
            compose_one(f);
        } catch (const InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    FragmentSpec source = shirt(Mode::warp);
    source.scribble_source[1] = {1e9f, 182.0f};  // the source is 320 x 240
    EXPECT_EQ(refusal(source),
              "fragments[0].scribbles.source[1]: (1e+09, 182) lies more than 4 image sizes outside the source image "
              "(320x240)");
    FragmentSpec moved = shirt(Mode::rigid);
    moved.transform.translate = {3e38f, 0.0f};
    EXPECT_EQ(refusal(moved),
              "fragments[0].transform.translate: moves the fragment's centre more than 4 canvas sizes outside the "
              "canvas (320x240)");
    moved.transform.translate = {-128.0f - 4.0f * 320.0f + 1.0f, 0.0f};  // the centre at x = -1279: placed
    EXPECT_EQ(refusal(moved), "accepted");
}

TEST(ComposeCli, WritesTheCompositionOrFailsCleanly)
{
    const fs::path dir = fresh_dir("celkit_compose_cli");
    fs::copy_file(source_file(), dir / "cartoon.png");
    std::ofstream(dir / "c.json") << R"({"canvas": {"size": [320, 240], "background": "#102030"},
      "fragments": [{"source": "cartoon.png", "select": {"points": [[128, 190]]},
                     "scribbles": {"source": [[80, 182], [176, 182]], "target": [[60, 100], [110, 80], [150, 110]]}}]})";
    const auto run = [&](const std::string& args) {
        const std::string command = std::string(CELKIT_CLI_PATH) + " compose --backend cpu " + args + " > " +
                                    (dir / "log.txt").string() + " 2>&1";
        return std::system(command.c_str());
    };
    ASSERT_EQ(run((dir / "c.json").string() + " -o " + (dir / "out.png").string()), 0) << read_text(dir / "log.txt");
    const compose::ComposeResult expected =
        compose::render_composition(compose::load_composition(dir / "c.json"), {}, {}, ops::Exec::cpu());
    const ImageF written = io::read_image(dir / "out.png").pixels;
    ASSERT_EQ(written.channels(), 3);
    for (std::size_t i = 0; i < written.data().size(); ++i)
        ASSERT_NEAR(written.data()[i], expected.image.data()[i], 0.5f / 255.0f + 1e-6f);

    std::ofstream(dir / "bad.json") << R"({"canvas": {"size": [320, 240]}, "fragments": [{"source": "missing.png",
      "select": {"points": [[1, 1]]}, "mode": "rigid"}]})";
    EXPECT_NE(run((dir / "bad.json").string() + " -o " + (dir / "bad.png").string()), 0);
    std::string log = read_text(dir / "log.txt");
    EXPECT_NE(log.find("fragments[0].source: file \"missing.png\" not found"), std::string::npos) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
    EXPECT_FALSE(fs::exists(dir / "bad.png"));

    std::ofstream(dir / "paper.json") << R"({"canvas": {"size": [320, 240]}, "fragments": [{"source": "cartoon.png",
      "select": {"points": [[3, 3]]}, "mode": "rigid"}]})";
    EXPECT_NE(run((dir / "paper.json").string() + " -o " + (dir / "paper.png").string()), 0);
    log = read_text(dir / "log.txt");
    EXPECT_NE(log.find("fragments[0].select: the selection selects no foreground region"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir / "paper.png"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
