// Layered EXR files: write_exr_layers / read_exr_channels round trips and refusals, and `celkit render
// --passes F.exr` holding exactly the passes that `--passes DIR` writes as loose files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "celkit/core/color_space.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "cli_test_util.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

ImageF ramp(int w, int h, int channels, float offset)
{
    ImageF image(w, h, channels);
    for (std::size_t i = 0; i < image.data().size(); ++i) image.data()[i] = offset + 0.001f * static_cast<float>(i);
    return image;
}

TEST(ExrLayers, RoundTripByNameWithChromaticities)
{
    const fs::path dir = fresh_dir("celkit_exr_layers");
    const ImageF color = ramp(37, 19, 4, 0.0f), normals = ramp(37, 19, 3, -1.0f), depth = ramp(37, 19, 1, 7.0f);
    io::write_exr_layers(dir / "l.exr", {{"color", &color, {"R", "G", "B", "A"}},
                                         {"normals", &normals, {"X", "Y", "Z"}},
                                         {"depth", &depth, {"Z"}}});
    const io::ExrChannels back = io::read_exr_channels(dir / "l.exr");
    // Sorted by name, as EXR readers expect.
    const std::vector<std::string> names{"color.A",   "color.B",   "color.G",   "color.R", "depth.Z",
                                         "normals.X", "normals.Y", "normals.Z"};
    EXPECT_EQ(back.names, names);
    ASSERT_TRUE(back.chromaticities.has_value());
    EXPECT_EQ(*back.chromaticities, io::kRec709Chromaticities);
    const auto same = [&](const std::string& name, const ImageF& image, int c) {
        const auto got = back.plane(name);
        const auto want = image.plane(c);
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], want[i]) << name << " at " << i;
    };
    same("color.R", color, 0), same("color.A", color, 3), same("normals.Y", normals, 1), same("depth.Z", depth, 0);
    EXPECT_THROW((void)back.plane("uv.U"), IoError);
    // An image reader of 1-4 channels refuses the 8-channel file, naming the layered reader.
    try {
        (void)io::read_image(dir / "l.exr");
        ADD_FAILURE() << "read_image took an 8-channel EXR";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("read_exr_channels"), std::string::npos) << e.what();
    }
    // A plain EXR still reads in celkit's R, G, B, A order.
    io::write_exr(dir / "rgba.exr", color);
    const ImageF plain = io::read_image(dir / "rgba.exr").pixels;
    for (int c = 0; c < 4; ++c) EXPECT_EQ(plain.plane(c)[5], color.plane(c)[5]);
    fs::remove_all(dir);
}

TEST(ExrLayers, RefusesInconsistentLayers)
{
    const fs::path dir = fresh_dir("celkit_exr_layers_bad");
    const ImageF a = ramp(8, 8, 2, 0.0f), b = ramp(9, 8, 1, 0.0f);
    EXPECT_THROW(io::write_exr_layers(dir / "x.exr", {{"a", &a, {"U", "V"}}, {"b", &b, {"Y"}}}), InvalidArgument);
    EXPECT_THROW(io::write_exr_layers(dir / "x.exr", {{"a", &a, {"U"}}}), InvalidArgument);
    EXPECT_THROW(io::write_exr_layers(dir / "x.exr", {{"a", &a, {"U", "U"}}}), InvalidArgument);
    EXPECT_THROW(io::write_exr_layers(dir / "x.exr", {}), InvalidArgument);
    EXPECT_FALSE(fs::exists(dir / "x.exr"));
    fs::remove_all(dir);
}

int render(const std::string& args, const fs::path& log)
{
    return std::system((std::string(CELKIT_CLI_PATH) + " render --backend cpu " +
                        CELKIT_ASSETS_DIR "/samples/character/scene.json " + args + " > " + log.string() + " 2>&1")
                           .c_str());
}

TEST(RenderPasses, OneLayeredExrHoldsTheLooseFilesPasses)
{
    const fs::path dir = fresh_dir("celkit_render_layers");
    ASSERT_EQ(render("-o " + (dir / "a.png").string() + " --passes " + (dir / "loose").string(), dir / "a.txt"), 0)
        << read_text(dir / "a.txt");
    ASSERT_EQ(render("-o " + (dir / "b.png").string() + " --passes " + (dir / "passes.exr").string(), dir / "b.txt"),
              0)
        << read_text(dir / "b.txt");
    const io::ExrChannels l = io::read_exr_channels(dir / "passes.exr");
    EXPECT_EQ(l.names.size(), 19u);
    const auto exact = [&](const char* file, const std::vector<std::string>& channels) {
        const ImageF loose = io::read_image(dir / "loose" / file).pixels;
        ASSERT_EQ(loose.channels(), static_cast<int>(channels.size())) << file;
        for (int c = 0; c < loose.channels(); ++c) {
            const auto layer = l.plane(channels[static_cast<std::size_t>(c)]);
            const auto want = loose.plane(c);
            ASSERT_EQ(layer.size(), want.size());
            for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(layer[i], want[i]) << channels[c] << " at " << i;
        }
    };
    exact("depth.exr", {"depth.Z"});
    exact("normals.exr", {"normals.X", "normals.Y", "normals.Z"});
    exact("uv.exr", {"uv.U", "uv.V"});
    exact("shading.exr", {"shading.R", "shading.G", "shading.B"});
    exact("ao.exr", {"ao.Y"});
    // The 16-bit label pass holds id / 65535, the layer the id itself; the 8-bit PNGs their rounding.
    const ImageF labels = io::read_image(dir / "loose" / "labels.png").pixels;
    const auto ids = l.plane("labels.Y");
    for (std::size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], std::round(labels.data()[i] * 65535.0f));
    const ImageF base = io::read_image(dir / "loose" / "color.png").pixels, frame = io::read_image(dir / "b.png").pixels;
    for (int c = 0; c < 3; ++c) {
        const std::string rgb(1, "RGB"[c]);
        const auto b = l.plane("base." + rgb), f = l.plane("color." + rgb);
        for (std::size_t i = 0; i < b.size(); ++i) {
            // The layers are scene-linear, the PNGs the same colours sRGB-encoded and rounded to bytes.
            ASSERT_NEAR(linear_to_srgb(b[i]), base.plane(c)[i], 0.5f / 255.0f + 1e-6f);
            ASSERT_NEAR(linear_to_srgb(f[i]), frame.plane(c)[i], 0.5f / 255.0f + 1e-6f);
        }
    }
    for (float a : l.plane("color.A")) ASSERT_EQ(a, 1.0f);
    EXPECT_EQ(l.chromaticities, std::optional(io::kRec709Chromaticities));
    // Shading and occlusion multiply the linear base colour: color = base x shading x ao x line art, so
    // away from the lines (line art 1) the product of the layers is the colour layer, to the bit.
    std::size_t products = 0, shaded = 0;
    for (std::size_t i = 0; i < l.plane("ao.Y").size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const std::string rgb(1, "RGB"[c]);
            const float product = l.plane("base." + rgb)[i] * l.plane("shading." + rgb)[i] * l.plane("ao.Y")[i];
            products += product == l.plane("color." + rgb)[i];
            shaded += l.plane("shading." + rgb)[i] < 0.99f;
        }
    EXPECT_GT(products, l.plane("ao.Y").size() * 3 * 9 / 10);
    EXPECT_GT(shaded, l.plane("ao.Y").size() / 10);  // the sample is shaded, so the check is not trivial
    // A frame written as EXR is the colour layer: linear, with the chromaticities stated.
    ASSERT_EQ(render("-o " + (dir / "f.exr").string(), dir / "f.txt"), 0) << read_text(dir / "f.txt");
    const io::ExrChannels f = io::read_exr_channels(dir / "f.exr");
    EXPECT_EQ(f.chromaticities, std::optional(io::kRec709Chromaticities));
    for (int c = 0; c < 3; ++c) {
        const std::string rgb(1, "RGB"[c]);
        const auto got = f.plane(rgb), want = l.plane("color." + rgb);
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], want[i]) << rgb << " at " << i;
    }
    // Several frames need a pattern; a directory-less name in one is refused before any work.
    EXPECT_NE(render("--frames 1-2 -o " + (dir / "f_%03d.png").string() + " --passes " + (dir / "p.exr").string(),
                     dir / "c.txt"),
              0);
    EXPECT_NE(read_text(dir / "c.txt").find("--passes"), std::string::npos) << read_text(dir / "c.txt");
    EXPECT_FALSE(fs::exists(dir / "f_001.png"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
