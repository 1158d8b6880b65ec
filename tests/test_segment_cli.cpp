// `celkit segment` end to end: a generated cartoon written to a fresh directory; the label map, class
// map, palette and preview must agree with each other and the known regions; bad input fails with one
// line naming the file and writes nothing.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "celkit/core/image_io.hpp"
#include "cli_test_util.hpp"
#include "segment_test_util.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

TEST(SegmentCli, WritesConsistentOutputs)
{
    const fs::path dir = fresh_dir("celkit_segment_cli");
    const sample::CartoonArt art = sample::make_cartoon({}, sample::default_cartoon_shapes());
    io::write_png(dir / "in.png", art.image);
    const std::string command = std::string(CELKIT_CLI_PATH) + " segment --backend cpu " + (dir / "in.png").string() +
                                " --labels " + (dir / "labels.png").string() + " --classes " +
                                (dir / "classes.png").string() + " --palette " + (dir / "palette.json").string() +
                                " --preview " + (dir / "preview.png").string() + " > " + (dir / "log.txt").string() +
                                " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << read_text(dir / "log.txt");
    const io::LoadedImage labels_file = io::read_image(dir / "labels.png");
    EXPECT_EQ(labels_file.bit_depth, 16);
    const ImageF& lf = labels_file.pixels;
    ASSERT_EQ(lf.width(), art.image.width());
    ImageI32 labels(lf.width(), lf.height(), 1);
    for (std::size_t p = 0; p < lf.plane_size(); ++p)
        labels.data()[p] = static_cast<int>(std::lround(lf.data()[p] * 65535.0f));
    for (const TruthRegion& r : match_regions(art, labels))
        if (r.area >= 100) {
            EXPECT_GE(r.iou, 0.9) << "shape " << r.shape;
        }

    const auto palette = nlohmann::json::parse(read_text(dir / "palette.json"));
    const auto& regions = palette.at("regions");
    EXPECT_EQ(palette.at("width"), art.image.width());
    const ImageF classes = io::read_image(dir / "classes.png").pixels;
    const ImageF preview = io::read_image(dir / "preview.png").pixels;
    ASSERT_EQ(preview.channels(), 3);
    for (std::size_t p = 0; p < labels.plane_size(); p += 7) {
        const int l = labels.data()[p];
        ASSERT_LE(l, static_cast<int>(regions.size()));
        const int cls = static_cast<int>(std::lround(classes.data()[p] * 255.0f));
        if (l == 0) {
            EXPECT_EQ(cls, 0);
            continue;
        }
        const auto& r = regions[static_cast<std::size_t>(l - 1)];
        EXPECT_EQ(r.at("id"), l);
        EXPECT_EQ(cls, r.at("class") == "foreground" ? 1 : 0);
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(std::lround(preview.plane(c)[p] * 255.0f), r.at("color")[static_cast<std::size_t>(c)].get<int>());
    }
    fs::remove_all(dir);
}

TEST(SegmentCli, BadInputFailsWithOneLineAndNoFiles)
{
    const fs::path dir = fresh_dir("celkit_segment_cli_bad");
    std::ofstream(dir / "broken.png") << "not a png";
    const std::string command = std::string(CELKIT_CLI_PATH) + " segment --backend cpu " +
                                (dir / "broken.png").string() + " --labels " + (dir / "labels.png").string() +
                                " --palette " + (dir / "palette.json").string() + " > " + (dir / "log.txt").string() +
                                " 2>&1";
    EXPECT_NE(std::system(command.c_str()), 0);
    const std::string log = read_text(dir / "log.txt");
    EXPECT_NE(log.find("broken.png"), std::string::npos) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
    EXPECT_FALSE(fs::exists(dir / "labels.png"));
    EXPECT_FALSE(fs::exists(dir / "palette.json"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
