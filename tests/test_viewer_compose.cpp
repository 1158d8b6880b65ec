// celkit-viewer's composition mode end to end, under Xvfb with the validation layer on (the viewer exits
// 3 on any validation error), on the generated cartoon of tools/segment_cartoon.hpp: a scripted
// composition saved by the window and composed again by `celkit compose` gives the window's canvas to
// the byte (the same Composer code, the canvas packed as the PNG writer rounds) and the same SVG, on
// the CPU and on the GPU backend; a warp
// undone restores the canvas before it, redone the warped one; bad actions stop the viewer with one line
// naming the script's line, exit 1, and nothing saved.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "celkit/core/image_io.hpp"
#include "segment_test_util.hpp"
#include "viewer_test_util.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

class ViewerCompose : public Viewer {
protected:
    void SetUp() override
    {
        Viewer::SetUp();
        sample::CartoonOptions o;
        o.noise = 0.0f;
        io::write_png(dir_ / "cartoon.png", sample::make_cartoon(o, sample::default_cartoon_shapes()).image);
    }
    // Runs the script (its text) in composition mode on dir_/COMPOSITION; the exit status.
    int viewer(const std::string& script, const char* composition = "comp.json", const char* extra = "")
    {
        std::ofstream(dir_ / "script.txt") << script;
        return run_in_xvfb("cd " + dir_.string() + " && " + CELKIT_VIEWER_PATH + " --composition " + composition +
                               " --canvas 300x220 --script script.txt " + extra,
                           "viewer.txt");
    }
};

// The number of canvas values (RGB, the canvas's top-left w x h of the screenshot) that differ from `ref`.
long canvas_differences(const ImageF& shot, const ImageF& ref)
{
    long differ = 0;
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x)
            for (int c = 0; c < 3; ++c) differ += shot.at(x, y, c) != ref.at(x, y, c);
    return differ;
}

// The canvas area (300 x 220) of a screenshot.
ImageF crop(const ImageF& shot)
{
    ImageF c(300, 220, 3);
    for (int y = 0; y < 220; ++y)
        for (int x = 0; x < 300; ++x)
            for (int k = 0; k < 3; ++k) c.at(x, y, k) = shot.at(x, y, k);
    return c;
}

// The shirt (a 108 x 38 box at (128, 182) with a 4 px outline) warped along a bend, and the ball
// turned, scaled and moved, over an empty canvas.
constexpr const char* kTwoFragments = R"(source cartoon.png
select points 128 190
mode uniform
source-scribble 80 182 176 182
target-scribble 40 100 90 80 140 110
add
select points 250 60
mode rigid
transform rotate 30
transform scale 0.8
transform translate -40 60
add
)";

// On either backend (the GPU one shares the window's device and queue with the presenter, from the
// worker thread) against `celkit compose` on the same backend.
TEST_F(ViewerCompose, SavedCompositionComposesToTheCanvas)
{
    for (const std::string backend : {"cpu", "gpu"}) {
        SCOPED_TRACE(backend);
        ASSERT_EQ(viewer(std::string(kTwoFragments) + "save\nexport-svg window.svg\nscreenshot shot.png\nquit\n", "comp.json",
                         ("--backend " + backend).c_str()),
                  0)
            << text_of("viewer.txt");
        const std::string cli = "cd " + dir_.string() + " && CELKIT_VALIDATION=1 " + CELKIT_CLI_PATH +
                                " compose comp.json -o ref.png --svg ref.svg --backend " + backend + log("compose.txt");
        ASSERT_EQ(run(cli), 0) << text_of("compose.txt");
        EXPECT_NE(text_of("compose.txt").find("2 fragments"), std::string::npos) << text_of("compose.txt");
        EXPECT_NE(text_of("viewer.txt").find("composing on " + backend), std::string::npos) << text_of("viewer.txt");
        const ImageF shot = io::read_image(dir_ / "shot.png").pixels, ref = io::read_image(dir_ / "ref.png").pixels;
        ASSERT_EQ(ref.width(), 300);
        ASSERT_EQ(ref.height(), 220);
        ASSERT_GT(shot.width(), ref.width());  // the source pane and the panel beside the canvas
        EXPECT_EQ(canvas_differences(shot, ref), 0);
        // The canvas shows the fragments (not only the white background).
        long ink = 0;
        for (int y = 0; y < ref.height(); ++y)
            for (int x = 0; x < ref.width(); ++x) ink += ref.at(x, y, 0) < 0.5f;
        EXPECT_GT(ink, 200);
        EXPECT_EQ(text_of("window.svg"), text_of("ref.svg"));
        EXPECT_NE(text_of("window.svg").find("<svg"), std::string::npos);
        fs::remove(dir_ / "comp.json");
    }
}

TEST_F(ViewerCompose, UndoOfAWarpRestoresTheCanvasAndRedoWarpsAgain)
{
    const std::string script = std::string(kTwoFragments) +
                               "screenshot before.png\n"
                               "select points 250 60\nmode warp\nsource-scribble 230 60 270 60\n"
                               "target-scribble 200 150 260 190\nscreenshot warped.png\n"
                               "undo\nscreenshot undone.png\nredo\nscreenshot redone.png\nquit\n";
    ASSERT_EQ(viewer(script), 0) << text_of("viewer.txt");
    const ImageF before = io::read_image(dir_ / "before.png").pixels, warped = io::read_image(dir_ / "warped.png").pixels;
    const ImageF undone = io::read_image(dir_ / "undone.png").pixels, redone = io::read_image(dir_ / "redone.png").pixels;
    long changed = 0;
    for (int y = 0; y < 220; ++y)
        for (int x = 0; x < 300; ++x) changed += warped.at(x, y, 0) != before.at(x, y, 0);
    EXPECT_GT(changed, 100);  // the warped draft is on the canvas
    const ImageF canvas_before = crop(before), canvas_warped = crop(warped);
    EXPECT_EQ(canvas_differences(undone, canvas_before), 0);
    EXPECT_EQ(canvas_differences(redone, canvas_warped), 0);
}

TEST_F(ViewerCompose, BadActionsStopWithOneLineAndSaveNothing)
{
    struct Case {
        std::string script, message;
    };
    const Case cases[] = {
        {"source cartoon.png\nselect points 5000 10\nadd\nsave\nquit\n",
         "script.txt:2: select points: (5000, 10) is outside the source (320x240)"},
        {"source cartoon.png\nadd\nsave\nquit\n", "script.txt:2: add: nothing is selected"},
        {"select points 10 10\n", "script.txt:1: select points: no source chosen yet"},
        {"source missing.png\n", "script.txt:1: source: "},
        {"source cartoon.png\nselect points 128 190\nmode warp\nadd\n", "script.txt:4: add: the fragment has no placement"},
        {"source cartoon.png\nselect wiggle 1 2\n", "script.txt:2: select: points, scribble or curve, not 'wiggle'"},
        {"undo\n", "script.txt:1: undo: nothing to undo"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.script);
        EXPECT_EQ(viewer(c.script), 1 << 8);
        const std::string out = text_of("viewer.txt");
        EXPECT_NE(out.find("celkit-viewer: error: " + c.message), std::string::npos) << out;
        EXPECT_FALSE(fs::exists(dir_ / "comp.json"));
    }
}

}  // namespace
}  // namespace celkit::test
