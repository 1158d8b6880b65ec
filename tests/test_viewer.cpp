// celkit-viewer end to end: run under Xvfb (xvfb-run, installed by tools/setup.sh) on the Vulkan device
// with the validation layer on (the viewer exits 3 on any validation error), its --screenshot of frames
// 1 and 3 of the bundled sample against `celkit render` of the same frame. Both render on the GPU
// through the same FrameRenderer and chain, and the viewer shows the frame at zoom 1 in the window's
// top-left corner: the image area must match within 1/255 per channel (the UI panel below it excluded).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "celkit/core/image_io.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

int run(const std::string& command) { return std::system(command.c_str()); }

class Viewer : public ::testing::Test {
protected:
    void SetUp() override
    {
        dir_ = fs::path(::testing::TempDir()) / ("celkit_viewer_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string log(const char* name) const { return " > " + (dir_ / name).string() + " 2>&1"; }
    fs::path dir_;
};

TEST_F(Viewer, ScreenshotShowsTheRenderedFrame)
{
    const std::string scene = std::string(CELKIT_ASSETS_DIR) + "/samples/character/scene.json";
    for (int frame : {1, 3}) {
        SCOPED_TRACE("frame " + std::to_string(frame));
        const fs::path shot = dir_ / ("shot" + std::to_string(frame) + ".png");
        const fs::path ref = dir_ / ("ref" + std::to_string(frame) + ".png");
        const std::string viewer = std::string("CELKIT_VALIDATION=1 xvfb-run -a -s '-screen 0 1280x1024x24' ") +
                                   CELKIT_VIEWER_PATH + " " + scene + " --chain-backend gpu --frame " +
                                   std::to_string(frame) + " --screenshot " + shot.string() + log("viewer.txt");
        ASSERT_EQ(run(viewer), 0) << viewer;
        const std::string render = std::string("CELKIT_VALIDATION=1 ") + CELKIT_CLI_PATH + " render " + scene +
                                   " --backend gpu --frame " + std::to_string(frame) + " -o " + ref.string() + log("render.txt");
        ASSERT_EQ(run(render), 0) << render;
        const ImageF a = io::read_image(shot).pixels, b = io::read_image(ref).pixels;
        ASSERT_GE(a.width(), b.width());
        ASSERT_GT(a.height(), b.height());  // the timeline panel below the frame
        double worst = 0.0, sum = 0.0;
        for (int y = 0; y < b.height(); ++y)
            for (int x = 0; x < b.width(); ++x)
                for (int c = 0; c < 3; ++c) {
                    const double d = std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c)));
                    worst = std::max(worst, d), sum += d;
                }
        std::printf("frame %d: viewer vs celkit render max %.4f, mean %.2e\n", frame, worst, sum / (3.0 * b.plane_size()));
        EXPECT_LE(worst, 1.0 / 255 + 1e-6);
        // The panel is drawn: its rows are not the white paper of the frame.
        double panel = 0.0;
        for (int x = 0; x < a.width(); ++x) panel += a.at(x, a.height() - 5, 0);
        EXPECT_LT(panel / a.width(), 0.5);
    }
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
