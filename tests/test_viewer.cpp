// celkit-viewer end to end: run under Xvfb (xvfb-run, installed by tools/setup.sh) on the Vulkan device
// with the validation layer on (the viewer exits 3 on any validation error), its --screenshot of frames
// 1 and 3 of the bundled sample against `celkit render --backend gpu` of the same frame. Both render
// through the same FrameRenderer and chain on the GPU (the viewer's solves on the host for frame 1,
// --solves auto on lavapipe, and on the device for frame 3), and the viewer shows the frame at zoom 1 in
// the window's top-left corner: the image area must match (the UI panel below it excluded) within
// kScreenTolerance per channel, and all but 0.1% of the values within one byte.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "viewer_test_util.hpp"

#include "celkit/core/image_io.hpp"
#include "celkit/ops/pack_rgba8.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;


// Both are sRGB encodings of the same linear frame, each rounded to a byte: one byte apart at most where
// the linear values agree. The solves of the two renders (host direct vs device multigrid, both to a 1e-5
// relative residual, and the GPU's float arithmetic) leave up to 1e-3 in linear light, which sRGB's
// steepest slope (12.92, at black) makes up to 3.3 bytes at the darkest pixels.
constexpr double kScreenTolerance = 1.0 / 255 + 12.92 * 1e-3 + 1e-6;

struct ScreenDiff {
    double worst = 0.0, mean = 0.0, over_one_byte = 0.0;  // the share of values more than a byte apart
};

// The image area of `shot` (at least `ref`'s size) against `ref`, channels 0-2.
ScreenDiff compare_screen(const ImageF& shot, const ImageF& ref)
{
    ScreenDiff r;
    double sum = 0.0, over = 0.0;
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                const double d = std::abs(double(shot.at(x, y, c)) - double(ref.at(x, y, c)));
                r.worst = std::max(r.worst, d), sum += d, over += d > 1.0 / 255 + 1e-6;
            }
    const double n = 3.0 * static_cast<double>(ref.plane_size());
    r.mean = sum / n, r.over_one_byte = over / n;
    return r;
}

void expect_screen_matches(const ImageF& shot, const ImageF& ref, const char* what)
{
    const ScreenDiff d = compare_screen(shot, ref);
    std::printf("%s: viewer vs celkit render max %.4f, mean %.2e, %.4f%% more than a byte apart\n", what, d.worst, d.mean,
                100.0 * d.over_one_byte);
    EXPECT_LE(d.worst, kScreenTolerance) << what;
    EXPECT_LE(d.over_one_byte, 1e-3) << what;
}

TEST_F(Viewer, ScreenshotShowsTheRenderedFrame)
{
    const std::string scene = std::string(CELKIT_ASSETS_DIR) + "/samples/character/scene.json";
    for (int frame : {1, 3}) {
        SCOPED_TRACE("frame " + std::to_string(frame));
        const fs::path shot = dir_ / ("shot" + std::to_string(frame) + ".png");
        const fs::path ref = dir_ / ("ref" + std::to_string(frame) + ".png");
        const std::string viewer = std::string(CELKIT_VIEWER_PATH) + " " + scene + " --chain-backend gpu --frame " +
                                   std::to_string(frame) + (frame == 3 ? " --solves gpu" : " --solves auto") +
                                   " --screenshot " + shot.string();
        ASSERT_EQ(run_in_xvfb(viewer, "viewer.txt"), 0) << viewer << "\n" << text_of("viewer.txt");
        const std::string render = std::string("CELKIT_VALIDATION=1 ") + CELKIT_CLI_PATH + " render " + scene +
                                   " --backend gpu --frame " + std::to_string(frame) + " -o " + ref.string() + log("render.txt");
        ASSERT_EQ(run(render), 0) << render;
        const ImageF a = io::read_image(shot).pixels, b = io::read_image(ref).pixels;
        ASSERT_GE(a.width(), b.width());
        ASSERT_GT(a.height(), b.height());  // the timeline panel below the frame
        expect_screen_matches(a, b, frame == 1 ? "frame 1" : "frame 3");
        // The panel is drawn: its rows are not the white paper of the frame.
        double panel = 0.0;
        for (int x = 0; x < a.width(); ++x) panel += a.at(x, a.height() - 5, 0);
        EXPECT_LT(panel / a.width(), 0.5);
    }
}

// A scripted session on a fresh copy of the sample (written by the generator): a new light and ambient,
// then a window resize and the normals pass. The first screenshot must equal `celkit render` of the scene with that light
// and ambient written into it, the second the (n + 1) / 2 view (ops::pack_rgba8_cpu) of the normals
// pass `celkit render --passes` writes; a script error is refused before the window opens.
TEST_F(Viewer, ScriptedLightAndPassMatchTheEngine)
{
    ASSERT_EQ(run(std::string(CELKIT_MAKE_SAMPLE_PATH) + " " + (dir_ / "sample").string() + log("make.txt")), 0);
    const fs::path scene = dir_ / "sample" / "scene.json";
    {  // the reference scene: the same with the light and ambient the script sets
        std::ifstream in(scene);
        nlohmann::json j = nlohmann::json::parse(in);
        j["shading"]["light"] = {-0.6, 0.3, 0.75};
        j["shading"]["ambient"] = 0.4;
        std::ofstream(dir_ / "sample" / "relit.json") << j.dump(2);
    }
    std::ofstream(dir_ / "script.txt") << "frame 1\nlight -0.6 0.3 0.75\nambient 0.4\nscreenshot " << (dir_ / "lit.png").string()
                                       << "\nresize 1100 760\npass normals\nscreenshot " << (dir_ / "normals.png").string() << "\nquit\n";
    const std::string viewer = std::string(CELKIT_VIEWER_PATH) + " " + scene.string() + " --script " + (dir_ / "script.txt").string();
    ASSERT_EQ(run_in_xvfb(viewer, "viewer.txt"), 0) << viewer << "\n" << text_of("viewer.txt");
    const std::string render = std::string("CELKIT_VALIDATION=1 ") + CELKIT_CLI_PATH + " render " +
                               (dir_ / "sample" / "relit.json").string() + " --backend gpu -o " + (dir_ / "ref.png").string() +
                               " --passes " + (dir_ / "passes").string() + log("render.txt");
    ASSERT_EQ(run(render), 0) << render;
    const ImageF lit = io::read_image(dir_ / "lit.png").pixels, ref = io::read_image(dir_ / "ref.png").pixels;
    const ImageF shot = io::read_image(dir_ / "normals.png").pixels, normals = io::read_image(dir_ / "passes" / "normals.exr").pixels;
    EXPECT_EQ(shot.width(), 1100);  // after the resize (the swapchain recreated)
    EXPECT_EQ(shot.height(), 760);
    const std::vector<std::uint8_t> expected = ops::pack_rgba8_cpu(normals, {0.5f, 0.5f});
    expect_screen_matches(lit, ref, "relit");
    double normals_worst = 0.0;
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(ref.width()) + static_cast<std::size_t>(x);
                normals_worst = std::max(normals_worst, std::abs(double(shot.at(x, y, c)) - expected[i * 4 + static_cast<std::size_t>(c)] / 255.0));
            }
    std::printf("normals view: max %.4f\n", normals_worst);
    EXPECT_LE(normals_worst, 1.0 / 255 + 1e-6);

    std::ofstream(dir_ / "bad.txt") << "frame 1\nlayer sparkle on\n";
    const std::string bad = std::string(CELKIT_VIEWER_PATH) + " " + scene.string() + " --script " + (dir_ / "bad.txt").string() +
                            log("bad_log.txt");
    EXPECT_EQ(run(bad), 1 << 8);
    std::ifstream err(dir_ / "bad_log.txt");
    const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("bad.txt:2: unknown layer 'sparkle'"), std::string::npos) << text;

    // Values a scene may not hold (once a crash: an occlusion radius of 1e30) are refused the same way.
    std::ofstream(dir_ / "huge.txt") << "occlusion 1e30 0.5\n";
    EXPECT_EQ(run(std::string(CELKIT_VIEWER_PATH) + " " + scene.string() + " --script " + (dir_ / "huge.txt").string() +
                  log("huge_log.txt")),
              1 << 8);
    std::ifstream huge(dir_ / "huge_log.txt");
    const std::string huge_text((std::istreambuf_iterator<char>(huge)), std::istreambuf_iterator<char>());
    EXPECT_NE(huge_text.find("huge.txt:1: occlusion radius must be in [0.2, 200]"), std::string::npos) << huge_text;
}

// Editing: a scripted scribble on frame 1 of a fresh sample copy repaints the frame, and the scene
// saved next to it and in another directory (paths re-expressed) both render, with `celkit render`,
// to what the window shows; the scribble did change the frame.
TEST_F(Viewer, ScriptedScribbleRepaintsAndSaves)
{
    ASSERT_EQ(run(std::string(CELKIT_MAKE_SAMPLE_PATH) + " " + (dir_ / "sample").string() + log("make.txt")), 0);
    const fs::path scene = dir_ / "sample" / "scene.json";
    fs::create_directories(dir_ / "elsewhere");
    std::ofstream(dir_ / "script.txt") << "scribble shoes 200 385 215 392 230 398 244 404 238 418 222 420 206 412\nsave " << (dir_ / "sample" / "edited.json").string()
                                       << "\nsave " << (dir_ / "elsewhere" / "edited.json").string() << "\nscreenshot "
                                       << (dir_ / "edited.png").string() << "\nquit\n";
    const std::string viewer = std::string(CELKIT_VIEWER_PATH) + " " + scene.string() + " --script " + (dir_ / "script.txt").string();
    ASSERT_EQ(run_in_xvfb(viewer, "viewer.txt"), 0) << viewer << "\n" << text_of("viewer.txt");
    const ImageF shot = io::read_image(dir_ / "edited.png").pixels;
    for (const fs::path& edited : {dir_ / "sample" / "edited.json", dir_ / "elsewhere" / "edited.json"}) {
        SCOPED_TRACE(edited.string());
        std::ifstream in(edited);
        EXPECT_EQ(nlohmann::json::parse(in)["scribbles"].size(), 18u);  // the sample's 17 and the new one
        const fs::path ref = dir_ / "ref.png";
        const std::string render = std::string(CELKIT_CLI_PATH) + " render " + edited.string() + " --backend gpu -o " +
                                   ref.string() + log("render.txt");
        ASSERT_EQ(run(render), 0) << render;
        expect_screen_matches(shot, io::read_image(ref).pixels, "edited");
    }
    const std::string original = std::string(CELKIT_CLI_PATH) + " render " + scene.string() + " --backend gpu -o " +
                                 (dir_ / "original.png").string() + log("render.txt");
    ASSERT_EQ(run(original), 0);
    const ImageF o = io::read_image(dir_ / "original.png").pixels;
    int changed = 0;
    for (int y = 0; y < o.height(); ++y)
        for (int x = 0; x < o.width(); ++x) changed += std::abs(o.at(x, y, 0) - shot.at(x, y, 0)) > 0.1f;
    EXPECT_GT(changed, 100) << "pixels the new scribble repainted";
}

TEST_F(Viewer, BadInputIsOneLineAndNonZero)
{
    const std::string bin = CELKIT_VIEWER_PATH;
    EXPECT_NE(run(bin + " " + (dir_ / "nope.json").string() + log("a.txt")), 0);
    EXPECT_NE(run(bin + " --frame 99 --screenshot " + (dir_ / "x.png").string() + log("b.txt")), 0);
    EXPECT_NE(run(bin + " --screenshot " + (dir_ / "x.jpg").string() + log("c.txt")), 0);
    EXPECT_NE(run("env -u DISPLAY " + bin + " --screenshot " + (dir_ / "x.png").string() + log("d.txt")), 0);
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
    EXPECT_FALSE(fs::exists(dir_ / "x.jpg"));
}

}  // namespace
}  // namespace celkit::test
