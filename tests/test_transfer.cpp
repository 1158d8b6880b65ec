// Transfer along a deformation (track/transfer.hpp): points moved and dropped, texture coordinates
// pushed forward exactly for affine motion (first-order splatting), and the uncovered pixels of a
// grown region extrapolated continuously (harmonic on both backends, thin-plate spline), against the
// analytic coordinates.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>

#include "celkit/track/transfer.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

// W(p) = R (p - c) + c + t for pixel centres, on the pixels where `keep` holds (NaN elsewhere).
ImageF affine_deformation(int w, int h, float degrees, float cx, float cy, float tx, float ty,
                          const std::function<bool(int, int)>& keep)
{
    const float a = degrees * std::numbers::pi_v<float> / 180.0f;
    ImageF d(w, h, 2, std::numeric_limits<float>::quiet_NaN());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!keep(x, y)) continue;
            const float px = x + 0.5f - cx, py = y + 0.5f - cy;
            d.at(x, y, 0) = std::cos(a) * px - std::sin(a) * py + cx + tx;
            d.at(x, y, 1) = std::sin(a) * px + std::cos(a) * py + cy + ty;
        }
    return d;
}

std::vector<Label> labels_tex()
{
    Label paper{"paper"}, cloth{"cloth"};
    cloth.kind = LabelKind::texture;
    return {paper, cloth};
}

ImageI32 disc(int w, int h, float cx, float cy, float r)
{
    ImageI32 l(w, h, 1, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (std::hypot(x + 0.5f - cx, y + 0.5f - cy) < r) l.at(x, y) = 1;
    return l;
}

ImageF identity(int w, int h)
{
    ImageF c(w, h, 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) c.at(x, y, 0) = x + 0.5f, c.at(x, y, 1) = y + 0.5f;
    return c;
}

class Transfer : public GpuTest {};

TEST_F(Transfer, MovesAndDropsPoints)
{
    const int w = 61, h = 43;
    const ImageF d = affine_deformation(w, h, 0.0f, 0, 0, 3.0f, -2.0f, [](int x, int) { return x < 50; });
    const auto q = track::move_point(d, {10.25f, 20.75f});
    ASSERT_TRUE(q);
    EXPECT_NEAR(q->x, 13.25f, 1e-4f);
    EXPECT_NEAR(q->y, 18.75f, 1e-4f);
    EXPECT_FALSE(track::move_point(d, {55.0f, 20.0f}));  // not registered
    const std::vector<Scribble> s{{1, {{10, 10}, {55, 10}, {20, 1}}, 3.0f, false}, {1, {{56, 5}}, 3.0f, false}};
    const std::vector<Scribble> moved = track::transfer_scribbles(s, d, w, h);
    ASSERT_EQ(moved.size(), 1u);          // the second scribble lost its only point
    ASSERT_EQ(moved[0].points.size(), 1u);  // (55, 10) unregistered, (20, 1) lands at y = -1: outside
    EXPECT_NEAR(moved[0].points[0].x, 13.0f, 1e-4f);
    DepthConstraint fb, eq;
    fb.front = {10, 10}, fb.back = {20, 20};
    eq.kind = DepthKind::equal;
    eq.equal = {{10, 10}, {55, 10}};
    const auto depth = track::transfer_depth({fb, eq}, d, w, h);
    ASSERT_EQ(depth.size(), 1u);  // the equal pair lost a point
    EXPECT_NEAR(depth[0].back.y, 18.0f, 1e-4f);
}

TEST_F(Transfer, PushedCoordinatesFollowAnAffineMotion)
{
    const int w = 101, h = 91;
    const float cx = 50, cy = 45, r = 30;
    const ImageI32 labels = disc(w, h, cx, cy, r);
    const float deg = 6.0f, tx = 2.5f, ty = -1.25f;
    const ImageF d = affine_deformation(w, h, deg, cx, cy, tx, ty, [&](int x, int y) { return labels.at(x, y) == 1; });
    // The moved disc (same shape: a rotation about its centre plus a shift).
    const ImageI32 next = disc(w, h, cx + tx, cy + ty, r);
    const track::CoordTransfer t = track::push_coords(identity(w, h), labels, d, next, labels_tex());
    const float a = -deg * std::numbers::pi_v<float> / 180.0f;
    double worst = 0.0;
    int covered = 0, inner = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float qx = x + 0.5f - cx - tx, qy = y + 0.5f - cy - ty;
            if (std::hypot(qx, qy) > r - 2.0f) continue;
            ++inner;
            if (!t.covered.at(x, y)) continue;
            ++covered;
            // The frame-1 point: W^-1 of the pixel centre.
            const float ex = std::cos(a) * qx - std::sin(a) * qy + cx, ey = std::sin(a) * qx + std::cos(a) * qy + cy;
            worst = std::max({worst, double(std::abs(t.coords.at(x, y, 0) - ex)), double(std::abs(t.coords.at(x, y, 1) - ey))});
        }
    EXPECT_EQ(covered, inner);  // every interior pixel is covered
    EXPECT_LT(worst, 0.02) << "max abs error of the pushed coordinates, px";
}

// A disc that grows by 5 px between frames (W = identity): the ring is extrapolated from coordinates
// shifted by (7, -3), then from rotated ones (affine fields). Thin-plate reproduces both; harmonic (of
// the offset, Neumann at the rim) keeps the shift exactly and bends a rotation's offset toward constant
// along the normal; both continuous at the border.
TEST_F(Transfer, ExtrapolationFillsAGrownRegion)
{
    const int w = 97, h = 89;
    const float cx = 48, cy = 44;
    const ImageI32 labels = disc(w, h, cx, cy, 25), next = disc(w, h, cx, cy, 30);
    const ImageF d = affine_deformation(w, h, 0, 0, 0, 0, 0, [&](int x, int y) { return labels.at(x, y) == 1; });
    const float a = 8.0f * std::numbers::pi_v<float> / 180.0f;
    struct Case {
        const char* name;
        std::function<std::array<float, 2>(float, float)> truth;
        double harmonic_tolerance;
    };
    const Case cases[] = {
        {"shift", [](float x, float y) { return std::array<float, 2>{x + 7.0f, y - 3.0f}; }, 0.05},
        {"rotation", [&](float x, float y) {
             return std::array<float, 2>{std::cos(a) * (x - cx) - std::sin(a) * (y - cy) + cx,
                                         std::sin(a) * (x - cx) + std::cos(a) * (y - cy) + cy};
         }, 1.0},
    };
    for (const Case& k : cases) {
        SCOPED_TRACE(k.name);
        ImageF coords(w, h, 2);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const auto v = k.truth(x + 0.5f, y + 0.5f);
                coords.at(x, y, 0) = v[0], coords.at(x, y, 1) = v[1];
            }
        const track::CoordTransfer t = track::push_coords(coords, labels, d, next, labels_tex());
        const ImageF tps = track::complete_coords(t, next, labels_tex(), track::Extrapolation::thin_plate, ops::Exec::cpu());
        const ImageF harm = track::complete_coords(t, next, labels_tex(), track::Extrapolation::harmonic, ops::Exec::cpu());
        const ImageF harm_gpu =
            track::complete_coords(t, next, labels_tex(), track::Extrapolation::harmonic, ops::Exec::gpu(context()));
        double tps_err = 0.0, harm_err = 0.0, gpu_diff = 0.0, jump = 0.0;
        int ring = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (next.at(x, y) != 1 || t.covered.at(x, y)) continue;
                ++ring;
                const auto truth = k.truth(x + 0.5f, y + 0.5f);
                for (int c = 0; c < 2; ++c) {
                    tps_err = std::max(tps_err, double(std::abs(tps.at(x, y, c) - truth[c])));
                    harm_err = std::max(harm_err, double(std::abs(harm.at(x, y, c) - truth[c])));
                    gpu_diff = std::max(gpu_diff, double(std::abs(harm.at(x, y, c) - harm_gpu.at(x, y, c))));
                }
                // Continuity: next to a covered pixel the step is the truth's step.
                if (x > 0 && t.covered.at(x - 1, y)) {
                    const auto left = k.truth(x - 0.5f, y + 0.5f);
                    jump = std::max(jump, double(std::abs((harm.at(x, y, 0) - harm.at(x - 1, y, 0)) - (truth[0] - left[0]))));
                }
            }
        ASSERT_GT(ring, 500);
        EXPECT_LT(tps_err, 0.05) << "thin-plate, max abs px";
        EXPECT_LT(harm_err, k.harmonic_tolerance) << "harmonic, max abs px";
        EXPECT_LT(jump, 0.2) << "harmonic step across the covered border, px";
        EXPECT_LT(gpu_diff, 0.05) << "harmonic CPU vs GPU, px";
        std::printf("%s: thin-plate %.3f px, harmonic %.3f px, step %.3f, CPU-GPU %.4f\n", k.name, tps_err, harm_err, jump, gpu_diff);
    }
    // A region that appears (nothing covers it) gets the identity of the new frame.
    ImageI32 appeared = next;
    appeared.at(2, 2) = 1;
    const track::CoordTransfer t = track::push_coords(identity(w, h), labels, d, next, labels_tex());
    const ImageF c2 = track::complete_coords(t, appeared, labels_tex(), track::Extrapolation::harmonic, ops::Exec::cpu());
    EXPECT_FLOAT_EQ(c2.at(2, 2, 0), 2.5f);
    EXPECT_FLOAT_EQ(c2.at(2, 2, 1), 2.5f);
}

}  // namespace
}  // namespace celkit::test
