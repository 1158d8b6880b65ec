// `celkit paint` end to end: a drawing with known regions and a scene (a colour, a texture and a
// transparent label) written to a fresh directory; the label pass (16-bit PNG) must hold the known
// regions and the painted frame the labels' colours.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "celkit/core/image_io.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

float ring_ink(float x, float y, float cx, float cy, float r) { return std::abs(std::hypot(x - cx, y - cy) - r) - 1.0f; }

TEST(PaintCli, LabelPassHoldsTheKnownRegions)
{
    const fs::path dir = fs::path(::testing::TempDir()) / ("celkit_paint_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "textures");
    const int w = 151, h = 83;
    ImageF art(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float ink = std::min(ring_ink(x + 0.5f, y + 0.5f, 40, 41, 30), ring_ink(x + 0.5f, y + 0.5f, 110, 41, 30));
            art.at(x, y) = 1.0f - 0.9f * std::clamp(0.5f - ink, 0.0f, 1.0f);
        }
    io::write_png(dir / "lineart.png", art);
    ImageF texture(4, 4, 3);
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < 16; ++i) texture.data()[static_cast<std::size_t>(c * 16 + i)] = c == 0 ? 0.2f : c == 1 ? 0.6f : 1.0f;
    io::write_png(dir / "textures" / "blue.png", texture);
    std::ofstream(dir / "scene.json") << R"({
  "frames": ["lineart.png"],
  "labels": [{"name": "paper", "transparent": true}, {"name": "red", "color": "#ff0000"},
             {"name": "blue", "texture": "textures/blue.png"}],
  "scribbles": [{"label": "red", "points": [[35, 40], [45, 42]]}, {"label": "blue", "points": [[110, 40]]},
                {"label": "paper", "points": [[3, 3], [140, 3]]}]
})";
    const std::string command = std::string(CELKIT_CLI_PATH) + " paint --backend cpu " + (dir / "scene.json").string() +
                                " -o " + (dir / "out.png").string() + " --labels " + (dir / "labels.png").string() +
                                " > " + (dir / "log.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;

    const ImageF labels = io::read_image(dir / "labels.png").pixels;
    const ImageF out = io::read_image(dir / "out.png").pixels;
    ASSERT_EQ(labels.width(), w);
    ASSERT_EQ(labels.height(), h);
    std::size_t wrong = 0, counted = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float dl = std::hypot(x + 0.5f - 40, y + 0.5f - 41), dr = std::hypot(x + 0.5f - 110, y + 0.5f - 41);
            if (std::abs(dl - 30) < 2.5f || std::abs(dr - 30) < 2.5f) continue;  // the strokes
            const int expected = dl < 30 ? 1 : dr < 30 ? 2 : 0;
            ++counted;
            const int got = static_cast<int>(std::lround(labels.at(x, y) * 65535.0f));
            wrong += got != expected;
            if (got != expected) continue;
            const float rgb[3][3] = {{1, 1, 1}, {1, 0, 0}, {0.2f, 0.6f, 1.0f}};
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.at(x, y, c), rgb[expected][c], 1.0f / 255) << x << "," << y;
        }
    EXPECT_LE(wrong, counted / 100) << "pixels off their known region";
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
