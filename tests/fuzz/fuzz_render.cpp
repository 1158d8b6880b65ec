// libFuzzer target of the whole frame pipeline on the CPU: the input is a scene file (JSON) for a tiny
// drawing (frame.png, 40x30, two shapes, written at start-up beside it); it is loaded, checked,
// painted (LazyBrush) and rendered with every pass, as `celkit render --backend cpu` does. Whatever
// the scene says, the result is an image or a celkit::Error.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/pixel_budget.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/track/sequence.hpp"

namespace {

namespace fs = std::filesystem;

fs::path g_dir;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    celkit::set_max_pixels(std::int64_t{1} << 20);
    g_dir = fs::temp_directory_path() / ("celkit_fuzz_render_" + std::to_string(::getpid()));
    fs::create_directories(g_dir);
    celkit::ImageF frame(40, 30, 1, 1.0f);  // white paper, a ring and a bar of ink
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) {
            const int dx = x - 12, dy = y - 15, r2 = dx * dx + dy * dy;
            if ((r2 >= 64 && r2 <= 100) || (x >= 26 && x <= 36 && (y == 6 || y == 24 || x == 26 || x == 36)))
                frame.at(x, y) = 0.0f;
        }
    celkit::io::write_png(g_dir / "frame.png", frame, 8);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        celkit::Scene scene = celkit::parse_scene(text, g_dir);
        if (scene.frames.size() > 2 || scene.labels.size() > 16) return 0;  // keep one run short
        const celkit::io::LoadedImage frame = celkit::io::read_image(scene.frames.front());
        celkit::check_points_inside(scene, frame.pixels.width(), frame.pixels.height());
        celkit::render::SceneAssets assets = celkit::render::load_scene_assets(scene);
        const celkit::ops::Exec cpu{};
        const celkit::ImageF grey = celkit::io::to_luminance(frame.pixels);
        const celkit::track::FrameState state = celkit::track::first_frame(scene, grey, {}, cpu);
        celkit::render::FrameRenderer renderer(scene.labels, std::move(assets), cpu);
        const celkit::render::FramePasses p =
            renderer.render(1, celkit::render::lineart_of(frame.pixels), state.labels, state.depth,
                            celkit::render::RenderSettings::of(scene));
        if (p.color.width() != frame.pixels.width()) __builtin_trap();
    } catch (const celkit::Error&) {
    }
    return 0;
}
