// Seed corpora of the fuzz targets, from the bundled assets: `celkit-fuzz-seeds ASSETS OUT` writes
// OUT/<target>/ for each target: the scene, composition and selection files of assets/samples; a
// frame of the character sample cut to 24x19 as 8- and 16-bit PNG (grey and RGBA), JPEG, EXR and PFM;
// small scenes for the tiny drawing of fuzz_render; and a segmentation cache entry's payload.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/segment/cache.hpp"

namespace fs = std::filesystem;

namespace {

void put(const fs::path& file, const std::string& text)
{
    std::ofstream(file, std::ios::binary) << text;
}

void copy_all(const fs::path& from_dir, const std::string& name_part, const fs::path& to)
{
    for (const auto& e : fs::recursive_directory_iterator(from_dir))
        if (e.is_regular_file() && e.path().extension() == ".json" &&
            e.path().filename().string().find(name_part) != std::string::npos)
            fs::copy_file(e.path(), to / e.path().filename(), fs::copy_options::overwrite_existing);
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: celkit-fuzz-seeds ASSETS_DIR OUT_DIR\n");
        return 2;
    }
    const fs::path assets = argv[1], out = argv[2];
    try {
        for (const char* t : {"scene", "composition", "selection", "png", "jpeg", "exr", "pfm", "render", "segcache"})
            fs::create_directories(out / t);
        copy_all(assets / "samples", "scene", out / "scene");
        copy_all(assets / "samples", "composition", out / "composition");
        copy_all(assets / "samples", "head", out / "selection");  // a selection file (beethoven/head.json)
        put(out / "selection" / "curve.json", R"({"curve": [[1, 1], [20, 2], [10, 15]], "closed": true, "force": true})");

        const celkit::ImageF frame = celkit::io::read_image(assets / "samples" / "character" / "frame01.png").pixels;
        celkit::ImageF small(24, 19, frame.channels());
        for (int c = 0; c < frame.channels(); ++c)
            for (int y = 0; y < 19; ++y)
                for (int x = 0; x < 24; ++x) small.at(x, y, c) = frame.at(x * frame.width() / 24, y * frame.height() / 19, c);
        celkit::ImageF grey = celkit::io::to_luminance(small);
        celkit::io::write_png(out / "png" / "rgba8.png", small, 8);
        celkit::io::write_png(out / "png" / "grey16.png", grey, 16);
        celkit::io::write_exr(out / "exr" / "rgba.exr", small);
        celkit::io::write_exr(out / "exr" / "grey.exr", grey);
        std::vector<std::string> rgba;
        for (int c = 0; c < small.channels(); ++c) rgba.emplace_back(1, "RGBA"[c]);
        celkit::io::write_exr_layers(out / "exr" / "layers.exr", {{"color", &small, rgba}, {"depth", &grey, {"Z"}}});
        celkit::io::write_pfm(out / "pfm" / "grey.pfm", grey);
        std::vector<unsigned char> rgb(24 * 19 * 3);
        for (int y = 0; y < 19; ++y)
            for (int x = 0; x < 24; ++x)
                for (int c = 0; c < 3; ++c)
                    rgb[static_cast<std::size_t>((y * 24 + x) * 3 + c)] =
                        static_cast<unsigned char>(255.0f * small.at(x, y, std::min(c, small.channels() - 1)));
        if (!stbi_write_jpg((out / "jpeg" / "rgb.jpg").c_str(), 24, 19, 3, rgb.data(), 80)) throw celkit::IoError("jpeg seed");
        // fuzz_segcache: the payload of a cache entry, the small frame segmented (CPU).
        const std::vector<char> entry =
            celkit::segment::encode_segmentation(celkit::segment::segment(small, {}, celkit::ops::Exec::cpu()));
        put(out / "segcache" / "small.bin", std::string(entry.begin(), entry.end()));

        // fuzz_render's drawing is 40x30: a ring around (12, 15) and a box from (26, 6) to (36, 24).
        put(out / "render" / "two_labels.json", R"({"frames": ["frame.png"],
  "labels": [{"name": "paper", "transparent": true}, {"name": "ring", "color": "#d04030"}, {"name": "box", "color": "#3060c0"}],
  "scribbles": [{"label": "paper", "points": [[1, 1], [38, 1]]}, {"label": "ring", "points": [[12, 15]], "width": 2},
                {"label": "box", "points": [[31, 15]]}],
  "depth": [{"front": [31, 15], "back": [12, 15]}],
  "shading": {"light": [0.4, 0.5, 0.77], "ambient": 0.25}, "rounding": {"strength": 0.5},
  "occlusion": {"radius": 4, "strength": 0.5}})");
        put(out / "render" / "gradient.json", R"({"frames": ["frame.png"],
  "labels": [{"name": "paper", "transparent": true},
             {"name": "ring", "color": "#ffffff", "gradient": [{"point": [8, 15], "color": "#ff0000"}, {"point": [16, 15], "color": "#0000ff"}]}],
  "scribbles": [{"label": "paper", "points": [[1, 1]]}, {"label": "ring", "points": [[12, 15]], "hard": true}],
  "depth": [{"equal": [[12, 15], [31, 15]]}]})");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "celkit-fuzz-seeds: %s\n", e.what());
        return 1;
    }
    return 0;
}
