// `celkit-make-sample [OUT_DIR] [--truth DIR]`: writes the bundled character sample (default
// assets/samples/character): frame01..12.png, 720x576 grey inked line art of a small cartoon character in a
// slowly changing pose (the front arm swings in to the hip across the shirt, the body drifts, the head
// tilts), four small tileable RGB textures, and scene.json, which paints the frames (labels, scribbles,
// depth, shading). --truth writes the ground truth for tests: labels and the motion of every drawn point.
// The same bytes on every run: all randomness is fixed-seed hash noise.
//
//
// The rig is in sample_character.*, the rasteriser in sample_raster.*, the scene in sample_scene.*;
// this file writes the frames, the textures, scene.json and the ground truth.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "sample_character.hpp"
#include "sample_raster.hpp"
#include "sample_scene.hpp"
#include "sample_textures.hpp"

namespace {

using namespace celkit::sample;
using celkit::ImageF;
namespace fs = std::filesystem;

std::string frame_name(const char* stem, int k, const char* extension = ".png")
{
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d%s", stem, k, extension);
    return name;
}

// Ground truth of the motion (--truth). For every pixel centre p of frame K inside a part (the part whose
// label truthKK.png holds), q = the rest point of that part under p, and:
//   flowKK_LL.exr (L = K + 1), channels R, G: where q lies in frame L, in pixel coordinates (pixel (x, y)
//     has its centre at (x + 0.5, y + 0.5)); NaN where a part in front hides q in frame L, and on paper;
//   originKK.exr, channels R, G, B: where q lies in frame 1 (what drift-free texture coordinates give it,
//     in frame-1 pixels; the identity in frame 1) and B = 1 where q is visible in frame 1, 0 where a part in
//     front hides it there; NaN on paper.
enum class MotionMap { next_frame, frame1 };

struct MotionStats {
    double max_motion = 0.0;  // px per frame, over the part pixels visible in the next frame
    std::size_t moved = 0;    // part pixels of frames 1..11 visible in the next frame
    std::size_t hidden = 0;   // part pixels of frames 1..11 hidden in the next frame
    std::size_t unseen = 0;   // part pixels of frames 2..12 hidden in frame 1
};

ImageF motion_map(MotionMap kind, const Frame& from, const std::vector<int>& owner, const Frame& to, MotionStats& stats)
{
    const bool next = kind == MotionMap::next_frame;
    ImageF map(frame_width, frame_height, next ? 2 : 3, std::numeric_limits<float>::quiet_NaN());
    for (int y = 0; y < frame_height; ++y)
        for (int x = 0; x < frame_width; ++x) {
            const int owner_index = owner[static_cast<std::size_t>(y) * frame_width + x];
            if (owner_index < 0) continue;
            const auto part = static_cast<std::size_t>(owner_index);
            const Vec2 p{x + 0.5, y + 0.5};
            const Vec2 there = to.parts[part].frame_point(from.parts[part].rest_point(p));
            const bool visible = !to.covered(there, part);
            if (next) {
                ++(visible ? stats.moved : stats.hidden);
                if (!visible) continue;
                stats.max_motion = std::max(stats.max_motion, length(there - p));
            } else {
                stats.unseen += visible ? 0 : 1;
                map.at(x, y, 2) = visible ? 1.0f : 0.0f;
            }
            map.at(x, y, 0) = static_cast<float>(there.x);
            map.at(x, y, 1) = static_cast<float>(there.y);
        }
    return map;
}

int run(const fs::path& out_dir, const std::string& truth_dir)
{
    fs::create_directories(out_dir / "textures");
    if (!truth_dir.empty()) fs::create_directories(truth_dir);
    std::vector<Frame> frames;
    Rendered first, previous;
    MotionStats stats;
    for (int k = 1; k <= frame_count; ++k) {
        frames.emplace_back(build_character(pose_for_frame(k - 1)));
        Rendered frame = render(frames.back());
        celkit::io::write_png(out_dir / frame_name("frame", k), frame.art);
        if (!truth_dir.empty()) {
            const fs::path dir(truth_dir);
            ImageF pass = frame.truth;
            for (float& v : pass.data()) v /= 65535.0f;
            celkit::io::write_png(dir / frame_name("truth", k), pass, 16);
            celkit::io::write_exr(dir / frame_name("origin", k, ".exr"),
                                  motion_map(MotionMap::frame1, frames.back(), frame.owner, frames.front(), stats));
            if (k > 1)
                celkit::io::write_exr(
                    dir / (frame_name("flow", k - 1, "_") + frame_name("", k, ".exr")),
                    motion_map(MotionMap::next_frame, frames[frames.size() - 2], previous.owner, frames.back(), stats));
        }
        if (k == 1) first = frame;
        previous = std::move(frame);
    }
    celkit::io::write_png(out_dir / "textures/cloth.png", cloth_texture());
    celkit::io::write_png(out_dir / "textures/noise.png", noise_texture());
    celkit::io::write_png(out_dir / "textures/stripes.png", stripes_texture());
    celkit::io::write_png(out_dir / "textures/dots.png", dots_texture());

    check_scene_against(first);
    const celkit::Scene scene = sample_scene(out_dir);
    celkit::parse_scene(celkit::scene_to_json(scene), out_dir);  // what the loader refuses is not written
    celkit::check_points_inside(scene, frame_width, frame_height);
    celkit::save_scene(scene, out_dir / "scene.json");
    std::printf("%s: %d frames %dx%d, 4 textures, scene.json (%zu labels, %zu scribbles, %zu depth constraints)\n",
                out_dir.string().c_str(), frame_count, frame_width, frame_height, scene.labels.size(),
                scene.scribbles.size(), scene.depth.size());
    if (!truth_dir.empty())
        std::printf(
            "%s: labels, motion (max %.2f px per frame; %zu part pixels move on, %zu are hidden in the next "
            "frame, %zu in frame 1)\n",
            truth_dir.c_str(), stats.max_motion, stats.moved, stats.hidden, stats.unseen);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"celkit-make-sample - writes the bundled character sample (frames, textures, scene.json)"};
    std::string out_dir = "assets/samples/character";
    std::string truth_dir;
    app.add_option("out_dir", out_dir, "output directory")->capture_default_str();
    app.add_option(
        "--truth", truth_dir,
        "also write the ground truth here: truth01..12.png, 16-bit label indices of the drawn parts (as `celkit "
        "paint --labels`); flow01_02..11_12.exr, where each part pixel's material point is in the next frame "
        "(NaN: hidden there, or paper); origin01..12.exr, where it was in frame 1 (and whether visible there)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        return run(out_dir, truth_dir);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "celkit-make-sample: error: %s\n", e.what());
        return 1;
    }
}
