// `celkit vectorize` end to end: a generated cartoon to SVG with --stats (zero gap pixels reported),
// a fragment by --select, and bad input failing with one line and no file.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "../tools/segment_cartoon.hpp"
#include "celkit/core/image_io.hpp"
#include "cli_test_util.hpp"
#include "test_vector_util.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args, const fs::path& log)
{
    return std::system(
        (std::string(CELKIT_CLI_PATH) + " vectorize --backend cpu " + args + " > " + log.string() + " 2>&1").c_str());
}

TEST(VectorCli, WritesSvgWithStatsAndFragments)
{
    const fs::path dir = fresh_dir("celkit_vector_cli");
    sample::CartoonOptions o;
    o.width = 160;
    o.height = 120;
    io::write_png(dir / "in.png", sample::make_cartoon(o, sample::default_cartoon_shapes()).image);
    ASSERT_EQ(run((dir / "in.png").string() + " -o " + (dir / "out.svg").string() + " --stats", dir / "log.txt"), 0)
        << read_text(dir / "log.txt");
    const std::string log = read_text(dir / "log.txt");
    EXPECT_NE(log.find("gap pixels       0\n"), std::string::npos) << log;
    const std::string svg = read_text(dir / "out.svg");
    EXPECT_EQ(xml_error(svg), "");
    const std::size_t whole = read_svg_paths(svg).size();

    // The left eye's white (shape 1 of the default cartoon, centre 0.33 w, 0.36 h, above its pupil).
    std::ofstream(dir / "sel.json") << "{\"points\": [[" << 0.33 * o.width << ", " << 0.36 * o.height - 6 << "]]}";
    ASSERT_EQ(run((dir / "in.png").string() + " -o " + (dir / "eye.svg").string() + " --select " +
                      (dir / "sel.json").string(),
                  dir / "log2.txt"),
              0)
        << read_text(dir / "log2.txt");
    const std::string eye = read_text(dir / "eye.svg");
    EXPECT_EQ(xml_error(eye), "");
    const std::vector<vector::FilledPath> paths = read_svg_paths(eye);
    EXPECT_GE(paths.size(), 2u);  // the region and its outline
    EXPECT_LT(paths.size(), whole);
    const vector::Raster r = vector::rasterize(paths, o.width, o.height, {});
    EXPECT_EQ(r.coverage.at(2, 2), 0.0f);  // the paper is not part of the fragment
    fs::remove_all(dir);
}

#ifdef CELKIT_RSVG_CONVERT
// Rendered by librsvg at 1:1, the SVG of the bundled cartoon covers every pixel opaquely: abutting
// anti-aliased edges leave no partly transparent seam (before the underlay: 16k pixels, alpha down to
// 0.7; with a 2 px underlay 2 pixels at 253/255 where three shapes meet).
TEST(VectorCli, SvgRendersWithoutSeams)
{
    const fs::path dir = fresh_dir("celkit_vector_seams");
    const std::string svg = (dir / "b.svg").string(), png = (dir / "b.png").string();
    ASSERT_EQ(std::system((std::string(CELKIT_CLI_PATH) + " vectorize --backend cpu " + CELKIT_ASSETS_DIR +
                           "/clipart/beethoveo_ganson.png -o " + svg + " > /dev/null")
                              .c_str()),
              0);
    ASSERT_EQ(std::system((std::string(CELKIT_RSVG_CONVERT) + " " + svg + " -o " + png).c_str()), 0);
    const ImageF r = io::read_image(png).pixels;
    ASSERT_EQ(r.width(), 587);
    ASSERT_EQ(r.height(), 576);
    long partial = 0;
    float lowest = 1.0f;
    if (r.channels() == 4)
        for (int y = 0; y < r.height(); ++y)
            for (int x = 0; x < r.width(); ++x) {
                const float a = r.at(x, y, 3);
                partial += a < 1.0f;
                lowest = std::min(lowest, a);
            }
    EXPECT_EQ(partial, 0);
    EXPECT_EQ(lowest, 1.0f);
    std::printf("rsvg-convert: %ld partly transparent pixels, lowest alpha %.4f\n", partial, lowest);
    fs::remove_all(dir);
}
#endif

TEST(VectorCli, BadInputFailsWithOneLineAndNoFile)
{
    const fs::path dir = fresh_dir("celkit_vector_cli_bad");
    std::ofstream(dir / "broken.png") << "not a png";
    EXPECT_NE(run((dir / "broken.png").string() + " -o " + (dir / "out.svg").string(), dir / "log.txt"), 0);
    const std::string log = read_text(dir / "log.txt");
    EXPECT_NE(log.find("broken.png"), std::string::npos) << log;
    EXPECT_EQ(log.rfind("celkit: error: ", 0), 0u) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
    EXPECT_FALSE(fs::exists(dir / "out.svg"));
    EXPECT_NE(run((dir / "broken.png").string() + " -o " + (dir / "out.png").string(), dir / "log2.txt"), 0);
    EXPECT_NE(read_text(dir / "log2.txt").find(".svg"), std::string::npos);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
