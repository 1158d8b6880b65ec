// The animation chain (track/sequence.hpp) on the generated sample animation with its ground truth
// (tools/make_sample.cpp --truth, run here into a fresh directory): the registration of frame 1 to 2
// against the true motion, the labels of every later frame against the true parts, and the drift of
// the carried texture coordinates against the true frame-1 positions.
//
// The bounds are the accuracy reached plus a margin (measured: 0.55 px mean endpoint error on line
// pixels, 0.47 px on all part pixels, 4.05 px mean drift at frame 12; IoU >= 0.95 on every frame); the
// issue's goals are 1 px on lines and 2 px inside. (The line error was 1.46 px while the outline ink
// that LazyBrush gives the paper stayed put with it: track::drawing_mask.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "celkit/core/image_io.hpp"
#include "celkit/track/sequence.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

std::string two(int k)
{
    char b[16];
    std::snprintf(b, sizeof b, "%02d", k);
    return b;
}

ImageI32 label_image(const ImageF& pass)
{
    ImageI32 l(pass.width(), pass.height(), 1);
    for (std::size_t i = 0; i < l.data().size(); ++i) l.data()[i] = static_cast<int>(std::lround(pass.data()[i] * 65535.0f));
    return l;
}

// Pixels at least 3 px from any change of the true label (the strokes between parts are ambiguous).
bool interior(const ImageI32& truth, int x, int y)
{
    const int l = truth.at(x, y);
    for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx) {
            const int qx = std::clamp(x + dx, 0, truth.width() - 1), qy = std::clamp(y + dy, 0, truth.height() - 1);
            if (truth.at(qx, qy) != l) return false;
        }
    return true;
}

class Animation : public ::testing::Test {
protected:
    static void SetUpTestSuite()
    {
        dir_ = fs::path(::testing::TempDir()) / ("celkit_animation_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        const std::string cmd = std::string(CELKIT_MAKE_SAMPLE_PATH) + " " + (dir_ / "sample").string() + " --truth " +
                                (dir_ / "truth").string() + " > " + (dir_ / "log.txt").string() + " 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    static fs::path dir_;
};
fs::path Animation::dir_;

TEST_F(Animation, ChainFollowsTheTrueMotion)
{
    const Scene scene = load_scene(dir_ / "sample" / "scene.json");
    const int frames = static_cast<int>(scene.frames.size());
    ASSERT_GE(frames, 8);
    const ops::Exec exec = ops::Exec::cpu();
    const track::SequenceParams params;
    auto grey = [&](int k) { return io::to_luminance(io::read_image(scene.frames[static_cast<std::size_t>(k - 1)]).pixels); };
    track::FrameState state = track::first_frame(scene, grey(1), params, exec);
    double min_iou = 1.0;
    for (int k = 2; k <= frames; ++k) {
        SCOPED_TRACE("frame " + std::to_string(k));
        ImageF w;
        const ImageF g = grey(k);
        track::FrameState next = track::next_frame(scene, state, g, params, exec, &w);
        if (k == 2) {
            // Registration 1 -> 2: endpoint error on line pixels and on all part pixels the truth moves.
            const ImageF flow = io::read_image(dir_ / "truth" / "flow01_02.exr").pixels;
            double line_err = 0.0, all_err = 0.0;
            int lines = 0, all = 0;
            for (int y = 0; y < flow.height(); ++y)
                for (int x = 0; x < flow.width(); ++x) {
                    if (std::isnan(flow.at(x, y, 0)) || std::isnan(w.at(x, y, 0))) continue;
                    const double e = std::hypot(w.at(x, y, 0) - flow.at(x, y, 0), w.at(x, y, 1) - flow.at(x, y, 1));
                    all_err += e, ++all;
                    if (state.grey.at(x, y) < 0.5f) line_err += e, ++lines;
                }
            ASSERT_GT(lines, 1000);
            std::printf("registration 1->2: mean endpoint error %.3f px on %d line pixels, %.3f px on %d part pixels\n",
                        line_err / lines, lines, all_err / all, all);
            EXPECT_LE(line_err / lines, 0.7);
            EXPECT_LE(all_err / all, 0.6);
        }
        // Labels: IoU per true label over interior pixels.
        const ImageI32 truth = label_image(io::read_image(dir_ / "truth" / ("truth" + two(k) + ".png")).pixels);
        for (std::size_t l = 0; l < scene.labels.size(); ++l) {
            std::size_t both = 0, either = 0;
            for (int y = 0; y < truth.height(); ++y)
                for (int x = 0; x < truth.width(); ++x) {
                    if (!interior(truth, x, y)) continue;
                    const bool a = next.labels.at(x, y) == static_cast<int>(l), b = truth.at(x, y) == static_cast<int>(l);
                    both += a && b, either += a || b;
                }
            if (either == 0) continue;
            min_iou = std::min(min_iou, double(both) / double(either));
            EXPECT_GE(double(both) / double(either), 0.95) << "label " << scene.labels[l].name;
        }
        state = std::move(next);
    }
    std::printf("labels: lowest IoU %.4f over the labels of frames 2..%d\n", min_iou, frames);
    // Drift of the carried coordinates at the last frame: on textured pixels whose material point was
    // visible in frame 1, |coords - true frame-1 position|.
    const ImageF origin = io::read_image(dir_ / "truth" / ("origin" + two(frames) + ".exr")).pixels;
    const ImageI32 truth = label_image(io::read_image(dir_ / "truth" / ("truth" + two(frames) + ".png")).pixels);
    double drift = 0.0;
    int count = 0;
    for (int y = 0; y < origin.height(); ++y)
        for (int x = 0; x < origin.width(); ++x) {
            if (std::isnan(origin.at(x, y, 0)) || origin.at(x, y, 2) < 0.5f || !interior(truth, x, y)) continue;
            if (scene.labels[static_cast<std::size_t>(state.labels.at(x, y))].kind != LabelKind::texture) continue;
            drift += std::hypot(state.coords.at(x, y, 0) - origin.at(x, y, 0), state.coords.at(x, y, 1) - origin.at(x, y, 1));
            ++count;
        }
    ASSERT_GT(count, 1000);
    std::printf("texture-coordinate drift at frame %d: mean %.3f px over %d textured pixels\n", frames, drift / count, count);
    EXPECT_LE(drift / count, 4.5);
}

// The drawing registered as a whole: shaded pixels and the ink that reaches them through ink, not an
// ink blob on the paper apart from it, nor the paper.
TEST(DrawingMask, OutlineInkJoinsTheDrawing)
{
    const std::vector<Label> labels{{"paper", LabelKind::transparent}, {"skin", LabelKind::color}};
    ImageI32 l(20, 12, 1, 0);
    ImageF grey(20, 12, 1, 1.0f);
    for (int y = 2; y < 10; ++y)
        for (int x = 2; x < 10; ++x) {
            const bool ring = x < 4 || x >= 8 || y < 4 || y >= 8;  // 2-px outline, all of it labelled paper
            if (ring)
                grey.at(x, y) = 0.1f;
            else
                l.at(x, y) = 1;
        }
    grey.at(15, 5) = grey.at(16, 5) = 0.2f;  // ink on the paper, apart from the drawing
    const ImageU8 m = track::drawing_mask(l, grey, labels, 0.5f);
    EXPECT_EQ(m.at(5, 5), 1);  // shaded
    EXPECT_EQ(m.at(2, 2), 1);  // the outline's outer corner, two ink pixels away from the shaded ones
    EXPECT_EQ(m.at(9, 6), 1);
    EXPECT_EQ(m.at(15, 5), 0);
    EXPECT_EQ(m.at(1, 1), 0);  // paper
    EXPECT_EQ(m.at(12, 6), 0);
    EXPECT_THROW(track::drawing_mask(l, ImageF(5, 5, 1, 1.0f), labels, 0.5f), InvalidArgument);
}

// A pin of frame 2 pulls the registration there: the pinned point lands near `to`, and the pin's
// carried point is reported in frame 2.
TEST_F(Animation, PinsPullTheRegistration)
{
    Scene scene = load_scene(dir_ / "sample" / "scene.json");
    auto grey = [&](int k) { return io::to_luminance(io::read_image(scene.frames[static_cast<std::size_t>(k - 1)]).pixels); };
    const ScenePoint from{345.5f, 270.5f};  // on the shirt
    const track::SequenceParams params;
    const ops::Exec exec = ops::Exec::cpu();
    const track::FrameState f1 = track::first_frame(scene, grey(1), params, exec);
    ImageF free_w;
    (void)track::next_frame(scene, f1, grey(2), params, exec, &free_w);
    const ScenePoint natural = *track::move_point(free_w, from);
    const ScenePoint to{natural.x + 6.0f, natural.y - 4.0f};
    scene.pins.push_back({2, from, to});
    const track::FrameState p1 = track::first_frame(scene, grey(1), params, exec);
    ImageF pinned_w;
    const track::FrameState p2 = track::next_frame(scene, p1, grey(2), params, exec, &pinned_w);
    const ScenePoint got = *track::move_point(pinned_w, from);
    const double before = std::hypot(natural.x - to.x, natural.y - to.y), after = std::hypot(got.x - to.x, got.y - to.y);
    std::printf("pin: %.2f px from its target without the pin, %.2f px with it\n", before, after);
    EXPECT_LT(after, 0.25 * before);
    ASSERT_EQ(p2.pin_points.size(), 1u);
    EXPECT_NEAR(p2.pin_points[0].x, got.x, 1e-3f);
}

// The chain's first step on the GPU (registration, extrapolation and the LoG prefilter there) against
// the CPU: labels and carried coordinates of frame 2.
class AnimationGpu : public GpuTest {};

TEST_F(AnimationGpu, FirstStepMatchesTheCpu)
{
    const Scene scene = load_scene(std::filesystem::path(CELKIT_ASSETS_DIR) / "samples/character/scene.json");
    auto grey = [&](int k) { return io::to_luminance(io::read_image(scene.frames[static_cast<std::size_t>(k - 1)]).pixels); };
    const track::SequenceParams params;
    const ops::Exec cpu = ops::Exec::cpu(), gpu = ops::Exec::gpu(context());
    const track::FrameState c2 = track::next_frame(scene, track::first_frame(scene, grey(1), params, cpu), grey(2), params, cpu);
    const track::FrameState g2 = track::next_frame(scene, track::first_frame(scene, grey(1), params, gpu), grey(2), params, gpu);
    std::size_t differ = 0;
    double coord_diff = 0.0;
    for (std::size_t i = 0; i < c2.labels.data().size(); ++i) {
        differ += c2.labels.data()[i] != g2.labels.data()[i];
        for (int c = 0; c < 2; ++c)
            coord_diff = std::max(coord_diff, double(std::abs(c2.coords.data()[i + c * c2.labels.plane_size()] -
                                                              g2.coords.data()[i + c * c2.labels.plane_size()])));
    }
    std::printf("frame 2, CPU vs GPU chain: %zu labels differ, coordinates max %.3f px\n", differ, coord_diff);
    EXPECT_LE(differ, c2.labels.data().size() / 1000);  // 0.1%
    EXPECT_LT(coord_diff, 1.0);
    EXPECT_EQ(c2.scribbles.size(), g2.scribbles.size());
}

}  // namespace
}  // namespace celkit::test
